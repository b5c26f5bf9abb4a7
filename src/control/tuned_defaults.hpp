#pragma once
// The defaults every trotting controller starts from, after the tuning protocol of
// docs/tuning.md (scripts/tune.py: the same budget of closed-loop runs for every controller,
// on tuning cases disjoint from the evaluation cases). The scenario factory builds each
// controller from these; a scenario's `gains:` multiplies them (control/… settings structs
// keep their untuned in-class values, the starting point of the tuning).
#include "control/acql_controller.hpp"
#include "control/gain_multipliers.hpp"
#include "control/cmpc_controller.hpp"
#include "control/l1_mpc_controller.hpp"
#include "control/opi_pinnpc_controller.hpp"

namespace pinnpc::control {

void scale_mpc_weights(mpc::MpcSettings& s, const GainMultipliers& g) noexcept;
void scale_pid_gains(PosePidSettings& p, const GainMultipliers& g) noexcept;
void scale_l1_gains(L1AdaptationSettings& a, const GainMultipliers& g) noexcept;
// The stance-force QP's weights: S's force rows ×qp_force, its moment rows ×qp_moment, α ×qp_reg.
void scale_qp_weights(StanceForceQpSettings& q, const GainMultipliers& g) noexcept;

// The NMPC's prediction model in opi-pinnpc.
enum class NmpcModel { pinn, srb_rk4 };

// cmpc with each payload knowledge (none: the classical cMPC; identified: OPI + cMPC; oracle).
CmpcSettings default_cmpc_settings(PayloadKnowledge knowledge);
// Multipliers of cmpc's oracle defaults (PayloadKnowledge::oracle) that give back its round-4
// gains: the gains the robot survey's calibration trots were developed with
// (experiments/adopt/robot_survey_calibration.cpp). The survey measures the robot, so its trot
// does not move with Kirin's later tuning rounds (docs/tuning.md "Round 5", "Round 6").
GainMultipliers cmpc_oracle_round4_from_defaults() noexcept;
// acql with its update law (paper: ACQL's published law, the default; opi_phase: the OPI phase).
AcqlSettings default_acql_settings(AcqlUpdateLaw law = AcqlUpdateLaw::paper);
OpiPinnpcSettings default_opi_pinnpc_settings(NmpcModel model);
L1MpcSettings default_l1_mpc_settings();

}  // namespace pinnpc::control
