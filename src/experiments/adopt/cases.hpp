#pragma once
// The closed-loop cases and controller variants of `pinnpc adopt` (docs/adopt.md): Kirin's
// tuning cases and evaluation cases (scripts/cases.py TUNING; STANDARD and HARD) scaled to the
// robot being adopted, the way docs/robots.md scales the controllers' defaults —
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

namespace pinnpc::experiments::adoption {

struct CasePush {
  double after_start_s = 0.0;        // s after the trot start
  Eigen::Vector2d force_W_N = Eigen::Vector2d::Zero();     // N, world x, y
  double duration_s = 0.2;           // s
};

struct TrotCase {
  std::string name;                  // [a-z0-9_.+-]+, the run folder
  double mass_kg = 0.0;              // payload, kg (unknown to every controller)
  Eigen::Vector2d offset_B_m = Eigen::Vector2d::Zero();    // m, payload CoM x, y in the torso frame (from the torso origin)
  double speed_mps = 0.2;            // m/s, forward
  double yaw_rad = 0.0;              // rad, heading
  std::vector<CasePush> pushes;
};

// What the cases are scaled by.
struct CaseScale {
  double robot_mass_kg = 50.0;       // kg, the robot without payload
  double stand_height_m = 0.38;      // m, base height standing
  double payload_trot_max_kg = 150;  // kg, the largest payload it trots with (adopt's bound stage)
};

std::vector<TrotCase> tuning_cases(const CaseScale& scale);      // 6
std::vector<TrotCase> evaluation_cases(const CaseScale& scale);  // 13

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
