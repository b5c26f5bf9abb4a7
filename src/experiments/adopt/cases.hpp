#pragma once
// The closed-loop cases and controller variants of `pinnpc adopt` (docs/adopt.md): Kirin's
// tuning cases and evaluation cases (the case sets of configs/cases: tuning; four of standard,
// one per CoM offset, and h01–h09 of hard) scaled to the robot being adopted, the way
// docs/robots.md scales the controllers' defaults —
//
//   payload masses  × 0.8 · payload_trot_max / 150 kg   (Kirin's cases reach 150 kg; the robot's
//                                                         found trotting bound, with a 20 % margin,
//                                                         as the datagen range of adopt)
//   push forces     × m / 50 kg
//   CoM offsets     × h / 0.38 m
//
// speeds, headings and times unchanged, every case ramps its speed over ramp_time_s. The tuning
// cases (6) and the evaluation cases (13) are disjoint: other masses, offsets, speeds, headings
// and pushes. A variant is a scenario `controller:` value and the gain multipliers its tuning
// searches (control::GainMultipliers names; docs/tuning.md).
#include <map>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "experiments/campaigns/case_sets.hpp"

namespace pinnpc::experiments::adoption {

// What the cases are scaled by.
struct CaseScale {
  double robot_mass_kg = 50.0;       // kg, the robot without payload
  double stand_height_m = 0.38;      // m, base height standing
  double payload_trot_max_kg = 150;  // kg, the largest payload it trots with (adopt's bound stage)
};

std::vector<TrotCase> tuning_cases(const CaseScale& scale);      // 6: the tuning set
std::vector<TrotCase> evaluation_cases(const CaseScale& scale);  // 13: m25, m50_x+0.05, m75_y-0.04, m100_x-0.05_y+0.03, h01–h09

struct Variant {
  std::string name;                  // the robot map's tuned_gains key (acql, cmpc, opi-cmpc, …)
  std::string controller;            // the scenario's `controller:` value, flow YAML, no gains
  double trot_start_s = 3.5;         // s, latest trot start (OPI ≤ 3 s, then 0.5 s standing)
  std::vector<std::string> gains;    // the multipliers its tuning searches
  bool uses_pinn = false;            // predicts with the robot's PINN
};

// The controllers adopt tunes and evaluates, in report order: the registry's variants acql,
// cmpc, opi-cmpc, opi-srb, opi-pinnpc, l1-mpc (each with every gain its controller takes).
const std::vector<Variant>& variants();

// How a case is run.
struct CaseRun {
  std::string robot;                          // MJCF, absolute
  std::string model;                          // PINN, absolute, for variants with uses_pinn ("" : the map's)
  std::map<std::string, double> gains;        // multipliers (a scenario's `gains:`), only those ≠ 1
  std::string estimator = "kf";               // kf | ground_truth
  int seed = 1;                               // the scenario's seed (sensor noise, identification), ≥ 1
  double trot_s = 10.0;                       // s of trot after trot_start_s (pushes ending later than 0.5 s before its end are dropped)
  double ramp_time_s = 0.5;                   // s, the speed's ramp
  double payload_override_kg = -1.0;          // ≥ 0: this payload instead of the case's
};

// The scenario of `variant` on `c` (docs/scenarios.md keys; `run.seed`, identification max 3 s,
// pitch −0.05 rad, the robot's standing height, trot 0.4 s / 0.5, the sensor noise of Kirin's
// campaigns — docs/ident.md's "noise on" values, configs/reproduce/paper.yaml).
std::string scenario_yaml(const Variant& variant, const TrotCase& c, const CaseRun& run);

// The point's folder name: "defaults" or "kd4_kp0.5" (sorted, 4 significant digits).
std::string point_key(const std::map<std::string, double>& gains);

}  // namespace pinnpc::experiments::adoption
