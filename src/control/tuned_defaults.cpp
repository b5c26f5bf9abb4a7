#include "control/tuned_defaults.hpp"

namespace pinnpc::control {

void scale_mpc_weights(mpc::MpcSettings& s, const GainMultipliers& g) noexcept {
  s.q_weights.head<6>() *= g.q_pose;
  s.q_weights.tail<6>() *= g.q_twist;
  s.r_weights *= g.r;
}

void scale_pid_gains(PosePidSettings& p, const GainMultipliers& g) noexcept {
  p.kp_position *= g.kp;
  p.kp_orientation *= g.kp;
  p.kd_position *= g.kd;
  p.kd_orientation *= g.kd;
  p.ki_position *= g.ki;
  p.ki_orientation *= g.ki;
}

void scale_qp_weights(StanceForceQpSettings& q, const GainMultipliers& g) noexcept {
  q.force_weight *= g.qp_force;
  q.moment_weight *= g.qp_moment;
  q.regularization *= g.qp_reg;
}

void scale_l1_gains(L1AdaptationSettings& a, const GainMultipliers& g) noexcept {
  a.cutoff *= g.omega_c;
  a.predictor_poles *= g.a_m;
}

namespace {

// The tuned multipliers of each variant's in-class defaults (docs/tuning.md): three rounds of
// `scripts/tune.py --budget 12 --jobs 2` (12 evaluations of the 6 tuning cases each), the
// second from the first's result after every controller got the same start (stand_time), the
// third from the second's (opi-pinnpc: from the start below); each value is the product of
// the rounds' multipliers.
constexpr GainMultipliers kCmpcNone{.q_pose = 64.0 * 2.0, .q_twist = 0.0625, .r = 0.5 * 0.25};
// OPI + cMPC after two rounds (also the start of opi-pinnpc's round 3, below).
constexpr GainMultipliers kCmpcIdentifiedRound2{.q_pose = 16.0, .q_twist = 0.125, .r = 1.0};
constexpr GainMultipliers kCmpcIdentified{.q_pose = 16.0 * 1.4142135623730951, .q_twist = 0.125, .r = 1.0};
constexpr GainMultipliers kCmpcOracle{.q_pose = 8.0 * 2.8284271247461903 * 2.0, .q_twist = 0.125, .r = 2.0};
// acql, the PID after rounds 1-3 (the OPI phase): the start of both update laws' rounds with
// the force QP's weights (docs/acql.md "Tuning"): 36 evaluations each, over kp, kd, ki and the
// QP's qp_force, qp_moment, qp_reg, three rounds of 12 from this start.
constexpr GainMultipliers kAcqlStart{.kp = 8.0, .kd = 2.0, .ki = 32.0};
constexpr GainMultipliers kAcqlOpiPhase{.kp = 2.0, .kd = 2.0, .ki = 0.25, .qp_force = 0.125, .qp_moment = 8.0, .qp_reg = 2.0};
constexpr GainMultipliers kAcqlPaper{.kp = 4.0, .kd = 4.0, .ki = 1.0, .qp_force = 0.125, .qp_moment = 8.0, .qp_reg = 0.25};
// opi-pinnpc, round 3 (docs/tuning.md): both predictors start from one point — the NMPC solves
// cmpc's problem, so its weights start from cmpc's tuned ones with the identified payload
// (kCmpcIdentified); the PID from opi-srb's round-2 gains; the proximal step weight 1e-4 —
// and each gets round 3's budget from there. The round-3 multipliers are on top of the start.
constexpr GainMultipliers kOpiStart{.q_pose = kCmpcIdentifiedRound2.q_pose, .q_twist = kCmpcIdentifiedRound2.q_twist,
                                    .r = kCmpcIdentifiedRound2.r, .kp = 2.0, .kd = 0.25, .ki = 4.0};
constexpr double kStepWeightStart = 1e-4;  // 1/N²
constexpr GainMultipliers kOpiPinnpcPinn{.q_pose = 2.0, .q_twist = 0.5, .r = 0.5, .kp = 2.0, .kd = 0.5, .ki = 2.0};
constexpr GainMultipliers kOpiPinnpcSrb{.q_pose = 2.0, .q_twist = 0.5, .r = 2.0, .kp = 2.0, .kd = 0.5, .ki = 2.0};
// Round 4 (session 17, docs/tuning.md "Round 4: the force QP's weights"): acql's tuning had
// searched its force QP's weights, so each opi-pinnpc variant got the same budget (36
// evaluations, `scripts/tune.py --variants opi-pinnpc,opi-srb --budget 36`) over its whole space
// from the round-3 point, the composite's force QP (qp_force, qp_moment, qp_reg) included; the
// multipliers are on top of round 3, the step weights absolute (round 3's: 5e-5 for both).
constexpr GainMultipliers kOpiPinnpcPinnRound4{.q_pose = 2.0, .q_twist = 0.5, .r = 2.0, .kp = 4.0, .kd = 0.25, .ki = 4.0,
                                               .qp_force = 0.25, .qp_moment = 4.0, .qp_reg = 4.0};
constexpr double kStepWeightPinnRound4 = 2.5e-5;  // 1/N²
constexpr GainMultipliers kOpiPinnpcSrbRound4{.q_pose = 8.0, .q_twist = 0.5, .r = 1.0, .kp = 4.0, .kd = 0.5, .ki = 4.0,
                                              .qp_force = 0.25, .qp_moment = 4.0, .qp_reg = 4.0};
constexpr double kStepWeightSrbRound4 = 1.25e-5;  // 1/N²
// l1-mpc: its MPC solves cmpc's problem with a model that, through the adaptation, knows what
// the payload does, so its weights start from OPI + cMPC's tuned ones (kCmpcIdentified; as
// opi-pinnpc's round 3 started from them), the L1 parameters from their in-class values
// (docs/l1-mpc.md); l1-mpc's own tuning rounds multiply this start.
constexpr GainMultipliers kL1Start = kCmpcIdentified;
// l1-mpc's rounds of scripts/tune.py --budget 12 --jobs 2 (docs/tuning.md), each from the last.
constexpr GainMultipliers kL1Round1{.q_pose = 0.5, .q_twist = 0.5, .r = 1.0, .omega_c = 0.5, .a_m = 0.5};
constexpr GainMultipliers kL1Round2{.q_pose = 1.0, .q_twist = 0.5, .r = 2.0, .omega_c = 1.0, .a_m = 0.5};
constexpr GainMultipliers kL1Round3{.q_pose = 1.0, .q_twist = 0.5, .r = 1.0, .omega_c = 1.0, .a_m = 2.0};

// Round 5 (session 18, docs/tuning.md "Round 5: in the evaluation's conditions"): every variant
// again, 36 evaluations each from its round-4 defaults, now with the evaluation's estimator
// (`kf`, with the attitude filter) and sensor noise (`scripts/tune.py --budget 36`; rounds 1-4
// ran the simulator's truth without noise). The multipliers are on top of each variant's
// earlier rounds; the step weights absolute.
constexpr GainMultipliers kCmpcNoneRound5{.q_pose = 2.0, .q_twist = 0.5, .r = 2.0};
constexpr GainMultipliers kCmpcIdentifiedRound5{.q_pose = 8.0, .q_twist = 0.0625};
constexpr GainMultipliers kCmpcOracleRound5{.q_pose = 8.0, .q_twist = 0.21022410381342865};  // 0.25 / 2^¼
constexpr double kSqrt2 = 1.4142135623730951;
constexpr GainMultipliers kAcqlPaperRound5{.kp = kSqrt2, .kd = kSqrt2, .qp_force = 0.5, .qp_moment = kSqrt2};
constexpr GainMultipliers kAcqlOpiPhaseRound5{.qp_moment = 4.0};
constexpr GainMultipliers kOpiPinnpcPinnRound5{.q_twist = 2.0, .kd = 0.25, .ki = 0.5, .qp_force = 0.5, .qp_moment = 2.0};
constexpr double kStepWeightPinnRound5 = 2.5e-5;  // 1/N², round 4's
constexpr GainMultipliers kOpiPinnpcSrbRound5{.q_pose = 2.0, .q_twist = 4.0, .r = 2.0, .kd = 0.25, .qp_force = 0.5,
                                              .qp_moment = 2.0, .qp_reg = 0.5};
constexpr double kStepWeightSrbRound5 = 6.25e-6;  // 1/N²
constexpr GainMultipliers kL1Round5{.q_twist = 0.125, .a_m = 0.5};

// Round 6 (session 21, docs/tuning.md "Round 6: tuning cases that reach the evaluation's
// range"): the same protocol and conditions as round 5 (36 evaluations each from the round-5
// defaults, kf with sensor noise), on the 8 tuning cases — t7_m145 and t8_m90_push150 added.
// On top of round 5; the step weights absolute.
constexpr GainMultipliers kCmpcNoneRound6{.q_pose = 1.8340080864093424, .q_twist = 0.5, .r = 1.189207115002721};  // 2^⅞, 2^¼
constexpr GainMultipliers kCmpcIdentifiedRound6{.q_pose = 0.5, .q_twist = 0.7071067811865476};
constexpr GainMultipliers kCmpcOracleRound6{.q_pose = 0.5221368912137069, .q_twist = 0.5};  // 2^(-15/16)
constexpr GainMultipliers kAcqlPaperRound6{.qp_force = 2.0, .qp_moment = 4.0, .qp_reg = 0.5};
constexpr GainMultipliers kAcqlOpiPhaseRound6{.kp = 2.0 * kSqrt2, .kd = 2.0, .ki = 2.0, .qp_force = 0.5, .qp_reg = kSqrt2};
constexpr GainMultipliers kOpiPinnpcPinnRound6{.q_pose = 2.0, .kd = 2.0};
constexpr double kStepWeightPinnRound6 = 2.5e-5;  // 1/N², round 4's (kept)
constexpr GainMultipliers kOpiPinnpcSrbRound6{.r = 2.0, .qp_force = 0.5, .qp_moment = 2.0, .qp_reg = 0.5};
constexpr double kStepWeightSrbRound6 = 1.25e-5;  // 1/N²
constexpr GainMultipliers kL1Round6{.omega_c = 0.5, .a_m = 4.0};

// Round 7 (session 22, docs/tuning.md "The PID on the plan"): the composites' PID on the NMPC's
// plan (PidTarget::plan), at the gains session 21's round for that target found (36 evaluations
// each from the round-6 defaults on the 8 tuning cases, kf with sensor noise). On top of round 6;
// the step weights absolute.
constexpr GainMultipliers kOpiPinnpcPinnRound7{.q_pose = 2.0, .q_twist = 0.125, .kp = 4.0, .kd = 2.0, .ki = 4.0,
                                               .qp_force = 2.0, .qp_moment = 4.0};
constexpr double kStepWeightPinnRound7 = 1.25e-5;  // 1/N²
constexpr GainMultipliers kOpiPinnpcSrbRound7{.q_pose = 2.0, .kp = 4.0, .kd = 0.5, .ki = 4.0, .qp_force = 2.0};
constexpr double kStepWeightSrbRound7 = 3.125e-6;  // 1/N²

}  // namespace

CmpcSettings default_cmpc_settings(PayloadKnowledge knowledge) {
  CmpcSettings s;
  s.payload.knowledge = knowledge;
  const bool none = knowledge == PayloadKnowledge::none, identified = knowledge == PayloadKnowledge::identified;
  scale_mpc_weights(s.mpc, none ? kCmpcNone : identified ? kCmpcIdentified : kCmpcOracle);
  scale_mpc_weights(s.mpc, none ? kCmpcNoneRound5 : identified ? kCmpcIdentifiedRound5 : kCmpcOracleRound5);
  scale_mpc_weights(s.mpc, none ? kCmpcNoneRound6 : identified ? kCmpcIdentifiedRound6 : kCmpcOracleRound6);
  return s;
}

GainMultipliers cmpc_oracle_round4_from_defaults() noexcept {
  return {.q_pose = 1.0 / (kCmpcOracleRound5.q_pose * kCmpcOracleRound6.q_pose),
          .q_twist = 1.0 / (kCmpcOracleRound5.q_twist * kCmpcOracleRound6.q_twist),
          .r = 1.0 / (kCmpcOracleRound5.r * kCmpcOracleRound6.r)};
}

AcqlSettings default_acql_settings(AcqlUpdateLaw law) {
  AcqlSettings s;
  s.update_law = law;
  const bool paper = law == AcqlUpdateLaw::paper;
  scale_pid_gains(s.pid, kAcqlStart);
  for (const GainMultipliers& g : {paper ? kAcqlPaper : kAcqlOpiPhase, paper ? kAcqlPaperRound5 : kAcqlOpiPhaseRound5,
                                   paper ? kAcqlPaperRound6 : kAcqlOpiPhaseRound6}) {
    scale_pid_gains(s.pid, g);
    scale_qp_weights(s.qp, g);
  }
  return s;
}

OpiPinnpcSettings default_opi_pinnpc_settings(NmpcModel model) {
  OpiPinnpcSettings s;
  const bool pinn = model == NmpcModel::pinn;
  const GainMultipliers& g = pinn ? kOpiPinnpcPinn : kOpiPinnpcSrb;
  scale_mpc_weights(s.mpc, kOpiStart);
  scale_pid_gains(s.pid, kOpiStart);
  for (const GainMultipliers& r : {g, pinn ? kOpiPinnpcPinnRound4 : kOpiPinnpcSrbRound4,
                                   pinn ? kOpiPinnpcPinnRound5 : kOpiPinnpcSrbRound5,
                                   pinn ? kOpiPinnpcPinnRound6 : kOpiPinnpcSrbRound6,
                                   pinn ? kOpiPinnpcPinnRound7 : kOpiPinnpcSrbRound7}) {
    scale_mpc_weights(s.mpc, r);
    scale_pid_gains(s.pid, r);
    scale_qp_weights(s.qp, r);
  }
  s.mpc.step_weight = pinn ? kStepWeightPinnRound7 : kStepWeightSrbRound7;
  s.pid_target = PidTarget::plan;
  return s;
}

L1MpcSettings default_l1_mpc_settings() {
  L1MpcSettings s;
  scale_mpc_weights(s.mpc, kL1Start);
  for (const GainMultipliers& g : {kL1Round1, kL1Round2, kL1Round3, kL1Round5, kL1Round6}) {
    scale_mpc_weights(s.mpc, g);
    scale_l1_gains(s.adaptation, g);
  }
  return s;
}

}  // namespace pinnpc::control
