// calibrate_estimator (experiments/adopt/robot_survey.hpp): the Kalman filter's contact model and
// covariances from the robot's own trots, docs/estimator.md "Calibration on another robot".
#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <utility>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/error.hpp"
#include "control/tuned_defaults.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/setup.hpp"
#include "closed_loop/loop.hpp"
#include "experiments/adopt/robot_survey.hpp"
#include "locomotion/kinematic_inertial_estimator.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace {

using locomotion::KinematicInertialEstimator;
using locomotion::KinematicInertialSettings;

// One control tick of a recorded run: what the filter reads, and the truth beside it.
struct RecordedTick {
  RobotMeasurement m;                   // the measurement (sensor noise on; its truth fields exact)
  std::array<bool, kNumLegs> planned{};  // the gait plan's stance flags at m.t
  bool tracking = false;                // the trot phase (the estimator's errors count)
  Vec12 qd_true = Vec12::Zero();        // rad/s | m/s, the joints' true velocities
};

struct Recording {
  double payload_kg = 0.0;
  std::vector<RecordedTick> ticks;
  // Per tick and leg: s since the planned touchdown and until the planned lift-off (inf in swing).
  std::vector<std::array<double, kNumLegs>> since_touchdown, until_liftoff;
};

// The stance timing of every tick from the recorded plan.
void stance_timing(Recording& r, double dt) {
  const std::size_t n = r.ticks.size();
  const double inf = std::numeric_limits<double>::infinity();
  r.since_touchdown.assign(n, {inf, inf, inf, inf});
  r.until_liftoff.assign(n, {inf, inf, inf, inf});
  for (int l = 0; l < kNumLegs; ++l) {
    double since = inf;
    for (std::size_t i = 0; i < n; ++i) {
      since = !r.ticks[i].planned[l] ? inf : (i > 0 && r.ticks[i - 1].planned[l] ? since + dt : 0.0);
      r.since_touchdown[i][l] = since;
    }
    double until = inf;
    for (std::size_t i = n; i-- > 0;) {
      until = !r.ticks[i].planned[l] ? inf : (i + 1 == n ? inf : (r.ticks[i + 1].planned[l] ? until + dt : 0.0));
      r.until_liftoff[i][l] = until;
    }
  }
}

// The scenario of a calibration trot with `payload_kg`: cmpc told the true mass, the estimator
// `estimator` ("ground_truth": the recordings; "kf": the closed-loop check).
Scenario calibration_scenario(const std::string& mjcf, const RobotDescription& robot, double payload_kg, int seed,
                              const EstimatorCalibrationOptions& o, const std::string& estimator) {
  Scenario sc;
  sc.file = "estimator calibration";
  sc.robot = mjcf;
  sc.controller.name = controller_name(ControllerId::cmpc);
  sc.controller.mass_model = ControllerConfig::MassModel::True;
  sc.controller.gains = control::cmpc_oracle_round4_from_defaults();  // the survey's trot at fixed gains
  sc.estimator = estimator;
  sc.identification.enabled = false;
  sc.payload.mass_kg = payload_kg;
  sc.seed = seed;
  sc.reference.height = robot.stand_height;
  sc.reference.yaw = 0.0;
  sc.reference.speed = o.speed_froude * std::sqrt(kGravity * robot.stand_height);
  sc.reference.ramp_time = 0.5;
  sc.duration = 0.5 + o.trot_time;  // the controller's stand time, then the trot
  if (o.sensor_noise) {  // docs/ident.md's values
    sc.noise = {seed, 0.02, 0.02, 0.0055, 0.04, 0.001};
  }
  return sc;
}

// A closed-loop trot of the robot with `payload_kg` (cmpc told the true mass, ground truth),
// recorded at every tick. Throws std::runtime_error if the robot falls.
Recording record_trot(const std::string& mjcf, double payload_kg, int seed, const EstimatorCalibrationOptions& o) {
  sim::Simulator sim(mjcf);
  const RobotDescription& robot = sim.description();
  const Scenario sc = calibration_scenario(mjcf, robot, payload_kg, seed, o, "ground_truth");
  prepare_simulator(sc, sim);
  const auto controller = make_controller(sc, robot, payload_spec(sc.payload));
  Recording rec;
  rec.payload_kg = payload_kg;
  rec.ticks.reserve(static_cast<std::size_t>(std::lround(sc.duration / sim.timestep())) + 1);
  closed_loop::FallCriteria fall;
  fall.reference_height_m = robot.stand_height;
  const closed_loop::LoopResult loop = closed_loop::run_loop(sim, *controller, sc.duration, fall, [&](closed_loop::LoopTick& t) {
    RecordedTick r;
    r.m = t.m;
    r.planned = t.telemetry.stance;
    r.tracking = t.telemetry.tracking;
    r.qd_true = sim.qvel().tail<kNumJoints>();
    rec.ticks.push_back(r);
    return closed_loop::LoopControl::next;
  });
  if (loop.fell)
    throw std::runtime_error(mjcf + ": the estimator calibration's trot with " + format_value(payload_kg) +
                             " kg fell at " + format_value(loop.fell_time_s) + " s");
  stance_timing(rec, sim.timestep());
  return rec;
}

// The same trot with the filter in the loop (calibration `cal` over the code defaults) under
// `controller`: cmpc told the true mass, or acql identifying the payload (its OPI phase first,
// then closed_loop_time of trot). The tracking position RMSE (truth against the reference) while
// trotting, m; a fall counts as 1 m.
double closed_loop_position_rmse(const std::string& mjcf, ControllerId controller, double payload_kg, int seed,
                                 const EstimatorCalibrationOptions& o, const EstimatorCalibration& cal) {
  sim::Simulator sim(mjcf);
  RobotDescription robot = sim.description();
  robot.estimator = cal;
  Scenario sc = calibration_scenario(mjcf, robot, payload_kg, seed, o, "kf");
  sc.duration = 0.5 + o.closed_loop_time;
  if (controller == ControllerId::acql) {
    sc.controller.name = controller_name(controller);
    sc.controller.mass_model = ControllerConfig::MassModel::Identified;
    sc.identification.enabled = true;
    sc.identification.max_time = 3.0;
    sc.duration += sc.identification.max_time;
  }
  prepare_simulator(sc, sim);
  const auto ctrl = make_controller(sc, robot, payload_spec(sc.payload));
  closed_loop::FallCriteria fall;
  fall.reference_height_m = robot.stand_height;
  double e2 = 0.0;
  long n = 0;
  const closed_loop::LoopResult loop = closed_loop::run_loop(sim, *ctrl, sc.duration, fall, [&](closed_loop::LoopTick& t) {
    if (t.telemetry.tracking) e2 += (t.m.p_WB - t.telemetry.x_ref.segment<3>(sx::p)).squaredNorm(), ++n;
    return closed_loop::LoopControl::next;
  });
  return loop.fell || n == 0 ? 1.0 : std::sqrt(e2 / n);
}

// Whether leg l's sample at tick i is a settled stance sample.
bool settled_stance(const Recording& r, std::size_t i, int l, const EstimatorCalibrationOptions& o) {
  const RecordedTick& t = r.ticks[i];
  return t.tracking && t.planned[l] && t.m.contact[l] && r.since_touchdown[i][l] >= o.stance_settle &&
         r.until_liftoff[i][l] >= o.stance_margin;
}

struct Sums {
  double n = 0, f = 0, d = 0, ff = 0, fd = 0, dd = 0;
  void add(double F, double delta) {
    n += 1, f += F, d += delta, ff += F * F, fd += F * delta, dd += delta * delta;
  }
  double stiffness() const { return fd > 0.0 ? ff / fd : 0.0; }  // k of δ = F / k
};

// Fits δ = F / k (and the affine δ₀ + F / k_affine) on the fit runs' stance samples.
double fit_stiffness(const std::vector<Recording>& runs, double radius, const EstimatorCalibrationOptions& o,
                     EstimatorCalibrationResult& res) {
  Sums all;
  for (const Recording& r : runs) {
    Sums run;
    for (std::size_t i = 0; i < r.ticks.size(); ++i) {
      const RobotMeasurement& m = r.ticks[i].m;
      const Mat3 R_WB = m.imu_quat.toRotationMatrix();
      for (int l = 0; l < kNumLegs; ++l) {
        Vec3 F_W;
        if (!settled_stance(r, i, l, o) || !locomotion::leg_ground_force_W(m, R_WB, l, F_W)) continue;
        const double delta = radius - m.p_WF[l].z();
        run.add(std::max(F_W.z(), 0.0), delta);
        all.add(std::max(F_W.z(), 0.0), delta);
      }
    }
    res.run_stiffness_N_per_m.push_back(run.stiffness());
  }
  if (all.n < 100 || all.fd <= 0.0)
    throw std::runtime_error("estimator calibration: too few stance samples with load (" + format_value(all.n) + ")");
  const double k = all.stiffness();
  res.stance_samples = static_cast<long>(all.n);
  res.mean_normal_force_N = all.f / all.n;
  res.mean_compression_m = all.d / all.n;
  const double ss_res = all.dd - 2.0 * all.fd / k + all.ff / (k * k);
  const double ss_tot = all.dd - all.d * all.d / all.n;
  res.stiffness_fit_r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  const double slope = (all.n * all.fd - all.f * all.d) / (all.n * all.ff - all.f * all.f);
  res.affine_stiffness_N_per_m = slope > 0.0 ? 1.0 / slope : 0.0;
  res.affine_offset_m = (all.d - slope * all.f) / all.n;
  const double ss_res_affine = (all.dd - all.d * all.d / all.n) - slope * (all.fd - all.f * all.d / all.n);
  res.affine_fit_r2 = ss_tot > 0.0 ? 1.0 - ss_res_affine / ss_tot : 0.0;
  return k;
}

// Calls f(m, F_W, w_W, leg) for every settled stance sample of the runs (settled_stance, a force from
// the efforts): the measurement (its truth fields exact), the leg's ground force from its efforts
// (world, the filter's), the shank's true angular velocity (world), and the leg.
template <class F>
void for_each_stance_sample(const std::vector<Recording>& runs, const RobotDescription& robot,
                            const EstimatorCalibrationOptions& o, F&& f) {
  for (const Recording& r : runs) {
    for (std::size_t i = 0; i < r.ticks.size(); ++i) {
      const RecordedTick& t = r.ticks[i];
      const RobotMeasurement& m = t.m;
      const Mat3 R_true = m.quat_WB.toRotationMatrix();
      for (int l = 0; l < kNumLegs; ++l) {
        Vec3 F_W;
        if (!settled_stance(r, i, l, o) || !locomotion::leg_ground_force_W(m, m.imu_quat.toRotationMatrix(), l, F_W))
          continue;
        const Vec3 w_W = R_true * locomotion::shank_angular_velocity_B(m.omega_B, m.q, t.qd_true, l, robot.knee);
        f(m, F_W, w_W, l);
      }
    }
  }
}

// Fits the rolling contact point's depth: the stance feet's true centre velocities (horizontal)
// against the filter's rolling model v = ω_shank × (ρ − f δ) e_z, δ = offset + F / k, for f.
double fit_rolling_fraction(const std::vector<Recording>& runs, const RobotDescription& robot, double k, double offset,
                            const EstimatorCalibrationOptions& o, EstimatorCalibrationResult& res) {
  const double radius = robot.foot_radius;
  double num = 0.0, den = 0.0;
  long n = 0;
  for_each_stance_sample(runs, robot, o, [&](const RobotMeasurement& m, const Vec3& F_W, const Vec3& w_W, int l) {
    const Vec3 a = w_W.cross(Vec3(0.0, 0.0, radius));
    const double delta = std::max(F_W.z(), 0.0) / k + (F_W.z() > 0.0 ? offset : 0.0);  // the filter's model
    const Vec3 b = w_W.cross(Vec3(0.0, 0.0, delta));
    const Vec3 v = m.v_WF[l];
    num += b.head<2>().dot((a - v).head<2>());
    den += b.head<2>().squaredNorm();
    ++n;
  });
  res.rolling_samples = n;
  return den > 0.0 ? std::clamp(num / den, 0.0, 1.0) : 0.5;
}

// Fits the contact point's creep: the stance feet's true contact-point velocities (horizontal:
// the centre's velocity less the rolling model's, fraction f) against the horizontal ground force
// from the legs' efforts, v = c F_h (least squares through 0; R² of that line).
double fit_creep_rate(const std::vector<Recording>& runs, const RobotDescription& robot, const KinematicInertialSettings& s,
                      const EstimatorCalibrationOptions& o, EstimatorCalibrationResult& res) {
  double fv = 0.0, ff = 0.0, vv = 0.0;
  long n = 0;
  for_each_stance_sample(runs, robot, o, [&](const RobotMeasurement& m, const Vec3& F_W, const Vec3& w_W, int l) {
    const double delta = std::max(F_W.z(), 0.0) / s.foot_stiffness + (F_W.z() > 0.0 ? s.foot_compression_offset : 0.0);
    const Vec3 v_roll = w_W.cross(Vec3(0.0, 0.0, robot.foot_radius - s.rolling_compression_fraction * delta));
    const Eigen::Vector2d slip = (m.v_WF[l] - v_roll).head<2>(), F = F_W.head<2>();
    fv += F.dot(slip), ff += F.squaredNorm(), vv += slip.squaredNorm();
    ++n;
  });
  res.creep_samples = n;
  const double c = ff > 0.0 ? fv / ff : 0.0;
  res.creep_fit_r2 = vv > 0.0 ? 1.0 - (vv - 2.0 * c * fv + c * c * ff) / vv : 0.0;
  return c;
}

// The filter with settings s replayed on run r: its errors against the truth while tracking.
EstimatorErrors replay(const Recording& r, const KinematicInertialSettings& s, const RobotDescription& robot) {
  KinematicInertialEstimator kf(robot.foot_radius, s, robot.knee);
  kf.reset(r.ticks.front().m);
  double n = 0, ep = 0, ev = 0, ez = 0, vx_est = 0, vx_true = 0;
  for (const RecordedTick& t : r.ticks) {
    kf.set_planned_stance(t.planned);
    kf.update(t.m);
    if (!t.tracking) continue;
    const State& x = kf.state();
    const Vec3 dp = x.segment<3>(sx::p) - t.m.p_WB, dv = x.segment<3>(sx::v) - t.m.v_WB;
    n += 1, ep += dp.squaredNorm(), ev += dv.squaredNorm(), ez += dp.z();
    vx_est += x(sx::v), vx_true += t.m.v_WB.x();  // heading +x
  }
  EstimatorErrors e;
  if (n == 0) return e;
  e.position_rmse_m = std::sqrt(ep / n);
  e.velocity_rmse_mps = std::sqrt(ev / n);
  e.height_bias_m = ez / n;
  e.forward_speed_ratio = vx_true != 0.0 ? vx_est / vx_true : 0.0;
  return e;
}

// The errors over several runs (RMSE over all their tracked samples, equal-length runs: the mean
// of squares; biases and ratios averaged).
EstimatorErrors replay_all(const std::vector<Recording>& runs, const KinematicInertialSettings& s, const RobotDescription& robot) {
  EstimatorErrors sum;
  double p2 = 0, v2 = 0;
  for (const Recording& r : runs) {
    const EstimatorErrors e = replay(r, s, robot);
    p2 += e.position_rmse_m * e.position_rmse_m, v2 += e.velocity_rmse_mps * e.velocity_rmse_mps;
    sum.height_bias_m += e.height_bias_m / runs.size();
    sum.forward_speed_ratio += e.forward_speed_ratio / runs.size();
  }
  sum.position_rmse_m = std::sqrt(p2 / runs.size());
  sum.velocity_rmse_mps = std::sqrt(v2 / runs.size());
  return sum;
}

// Coordinate search of the covariances on the fit runs: cost = position RMSE / the code
// defaults' + velocity RMSE / the code defaults'.
KinematicInertialSettings search_covariances(const std::vector<Recording>& runs, KinematicInertialSettings s, const RobotDescription& robot,
                                             const EstimatorErrors& ref, const EstimatorCalibrationOptions& o, int& evals) {
  static constexpr std::array<const char*, 5> kSearched = {"process_velocity", "process_foot_stance", "meas_foot_position",
                                                          "meas_foot_velocity", "meas_foot_height"};
  const auto cost = [&](const KinematicInertialSettings& t) {
    ++evals;
    const EstimatorErrors e = replay_all(runs, t, robot);
    return e.position_rmse_m / ref.position_rmse_m + e.velocity_rmse_mps / ref.velocity_rmse_mps;
  };
  KinematicInertialSettings defaults;  // the code defaults: the centre of each covariance's window
  double best = cost(s);
  for (int pass = 0; pass < o.search_passes; ++pass) {
    bool moved = false;
    for (const char* name : kSearched) {
      const auto range = std::find_if(kEstimatorCalibrationFields.begin(), kEstimatorCalibrationFields.end(),
                                      [&](const EstimatorCalibrationField& f) { return std::string_view(f.name) == name; });
      for (const double factor : {o.search_factor, 1.0 / o.search_factor}) {
        bool improved = true;
        while (improved) {  // keep going in a direction while it helps
          KinematicInertialSettings t = s;
          double& v = *locomotion::kinematic_inertial_field(t, name);
          const double code = *locomotion::kinematic_inertial_field(defaults, name);
          v = std::clamp(v * factor, std::max({range->lo, 1e-6, code / o.search_range}), std::min(range->hi, code * o.search_range));
          if (v == *locomotion::kinematic_inertial_field(s, name)) break;  // at the window's edge
          const double c = cost(t);
          improved = c < best - 1e-4;
          if (improved) s = t, best = c, moved = true;
        }
      }
    }
    if (!moved) break;
  }
  return s;
}

// The compression model that fits the compression data better (R² of δ on F): proportional
// δ = F / k, or affine δ₀ + F / k_affine (δ₀ > 0), and the rolling fraction's fit for it.
void choose_compression_model(const std::vector<Recording>& fit, const RobotDescription& robot, const EstimatorCalibrationOptions& o,
                              EstimatorCalibrationResult& res, KinematicInertialSettings& s) {
  const bool affine = res.affine_offset_m > 0.0 && res.affine_stiffness_N_per_m > 0.0 &&
                      res.affine_fit_r2 > res.stiffness_fit_r2;
  res.compression_model = affine ? "affine" : "proportional";
  s.foot_stiffness = affine ? res.affine_stiffness_N_per_m : res.proportional_stiffness_N_per_m;
  s.foot_compression_offset = affine ? res.affine_offset_m : 0.0;
  // The fitted fraction is reported, not applied: the filter keeps MuJoCo's contact point at the
  // middle of the penetration (0.5), which the fit confirms once the shank rate has the revolute
  // knee's rate (go-class 0.54, Kirin 0.51; 0.93 on go-class without it: docs/estimator.md).
  res.rolling_fraction_fit = fit_rolling_fraction(fit, robot, s.foot_stiffness, s.foot_compression_offset, o, res);
  res.creep_rate_fit = fit_creep_rate(fit, robot, s, o, res);
}

// The fit runs' planned stance time (s): the median over the stance samples of since-touchdown +
// until-lift-off (complete stances only).
double planned_stance_time(const std::vector<Recording>& runs, double dt) {
  std::vector<double> d;
  for (const Recording& r : runs)
    for (std::size_t i = 0; i < r.ticks.size(); ++i)
      for (int l = 0; l < kNumLegs; ++l)
        if (std::isfinite(r.since_touchdown[i][l]) && std::isfinite(r.until_liftoff[i][l]))
          d.push_back(r.since_touchdown[i][l] + r.until_liftoff[i][l] + dt);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// The stance feet's mean |vertical speed| (truth) per 10 ms bin since the planned touchdown.
std::vector<double> settle_speed(const std::vector<Recording>& runs, double stance_s) {
  const int bins = std::max(1, static_cast<int>(std::ceil(stance_s / 0.01)));
  std::vector<double> sum(bins, 0.0), n(bins, 0.0);
  for (const Recording& r : runs)
    for (std::size_t i = 0; i < r.ticks.size(); ++i)
      for (int l = 0; l < kNumLegs; ++l) {
        const RecordedTick& t = r.ticks[i];
        if (!t.tracking || !t.planned[l] || !t.m.contact[l] || !std::isfinite(r.since_touchdown[i][l])) continue;
        const int b = static_cast<int>(r.since_touchdown[i][l] / 0.01);
        if (b < bins) sum[b] += std::abs(t.m.v_WF[l].z()), n[b] += 1;
      }
  for (int b = 0; b < bins; ++b) sum[b] = n[b] > 0 ? sum[b] / n[b] : 0.0;
  return sum;
}

// Scans the touchdown trust ramp on the fit runs with the covariance search's cost (the scan
// replaces s.trust_ramp_time with the best ramp; the scan's figures into res).
void scan_trust_ramp(const std::vector<Recording>& runs, KinematicInertialSettings& s, const RobotDescription& robot,
                     const EstimatorErrors& ref, const EstimatorCalibrationOptions& o, EstimatorCalibrationResult& res) {
  res.ramp_scan_s.clear(), res.ramp_scan_cost.clear();
  const double top = o.ramp_scan_max_fraction * res.planned_stance_s;
  double best = std::numeric_limits<double>::infinity(), best_ramp = s.trust_ramp_time;
  for (int j = 1; j * o.ramp_scan_step <= top + 1e-12; ++j) {
    KinematicInertialSettings t = s;
    t.trust_ramp_time = j * o.ramp_scan_step;
    const EstimatorErrors e = replay_all(runs, t, robot);
    const double c = e.position_rmse_m / ref.position_rmse_m + e.velocity_rmse_mps / ref.velocity_rmse_mps;
    res.ramp_scan_s.push_back(t.trust_ramp_time), res.ramp_scan_cost.push_back(c);
    if (c < best) best = c, best_ramp = t.trust_ramp_time;
  }
  s.trust_ramp_time = best_ramp;
}

// The creep the stance data must show for the closed-loop check to try modelling it (R² of the
// creep fit; Kirin 0.002, go-class 0.14), and the fractions of the fitted rate it tries: the fit
// pools the stance's elastic back-and-forth with the creep, so the whole rate over-corrects
// (go-class's evaluation with the whole rate: estimator 2.5 → 13.6 mm; docs/estimator.md "Foot creep").
constexpr double kCreepShown = 0.05;
constexpr std::array<std::pair<const char*, double>, 2> kCreepFractions = {
    {{"scanned_ramp+creep/16", 1.0 / 16}, {"scanned_ramp+creep/8", 1.0 / 8}}};

EstimatorCalibration calibration_of(const KinematicInertialSettings& s);

// The closed-loop check: each candidate runs the fit payloads' trots again with the filter in the
// loop under cmpc told the true mass and under acql identifying the payload, closed_loop_seeds
// times with other seeds (the same seeds for every candidate: a paired comparison); the sum of the
// two controllers' mean tracking position RMSE decides (closed_loop_pick), the incumbent the
// reference when there is one, else the scanned ramp: cand[reference]. Fills res.closed_loop_*.
void choose_in_closed_loop(const std::string& mjcf, const EstimatorCalibrationOptions& o,
                           const std::function<double(double)>& payload,
                           const std::vector<std::pair<std::string, KinematicInertialSettings>>& cand, int reference,
                           EstimatorCalibrationResult& res) {
  res.closed_loop_candidates.clear();
  res.closed_loop_position_rmse_m.assign(cand.size(), 0.0);
  const auto runs = static_cast<double>(o.fit_payload_ratios.size() * o.closed_loop_seeds);
  for (std::size_t k = 0; k < cand.size(); ++k) {
    res.closed_loop_candidates.push_back(cand[k].first);
    for (const ControllerId controller : {ControllerId::cmpc, ControllerId::acql}) {
      double sum = 0.0;
      int run_seed = 1;
      for (int rep = 0; rep < o.closed_loop_seeds; ++rep)
        for (const double r : o.fit_payload_ratios)
          sum += closed_loop_position_rmse(mjcf, controller, payload(r), run_seed++, o, calibration_of(cand[k].second));
      res.closed_loop_position_rmse_m[k] += sum / runs;
    }
  }
  res.closed_loop_reference = reference;
  res.closed_loop_seeds = o.closed_loop_seeds;
  res.closed_loop_choice = closed_loop_pick(res.closed_loop_position_rmse_m, reference, o.closed_loop_margin);
}

EstimatorCalibration calibration_of(const KinematicInertialSettings& s) {
  EstimatorCalibration c;
  KinematicInertialSettings copy = s;
  for (const auto& f : kEstimatorCalibrationFields) c.*f.member = *locomotion::kinematic_inertial_field(copy, f.name);
  return c;
}

}  // namespace

int closed_loop_pick(const std::vector<double>& rmse, int reference, double margin) {
  if (reference < 0 || reference >= static_cast<int>(rmse.size()))
    throw std::invalid_argument("closed_loop_pick: reference " + std::to_string(reference) + " outside the " +
                                std::to_string(rmse.size()) + " candidates");
  int best = reference;
  const double bar = (1.0 - margin) * rmse[reference];
  for (std::size_t k = 0; k < rmse.size(); ++k)
    if (rmse[k] < bar && rmse[k] < rmse[best]) best = static_cast<int>(k);
  return best;
}

void EstimatorCalibrationOptions::validate() const {
  const char* src = "calibration options";
  require_setting(!fit_payload_ratios.empty(), src, "fit_payload_ratios", "at least one payload", 0.0);
  for (const double r : fit_payload_ratios)
    require_setting(std::isfinite(r) && r >= 0.0, src, "fit_payload_ratios", "ratios ≥ 0", r);
  require_setting(std::isfinite(holdout_payload_ratio) && holdout_payload_ratio >= 0.0, src, "holdout_payload_ratio",
                  "a ratio ≥ 0", holdout_payload_ratio);
  require_setting(std::isfinite(trot_time) && trot_time > 0.0, src, "trot_time", "a time > 0 s", trot_time);
  require_setting(std::isfinite(speed_froude) && speed_froude > 0.0, src, "speed_froude", "a Froude speed > 0", speed_froude);
  require_setting(std::isfinite(stance_settle) && stance_settle >= 0.0, src, "stance_settle", "a time ≥ 0 s", stance_settle);
  require_setting(std::isfinite(stance_margin) && stance_margin >= 0.0, src, "stance_margin", "a time ≥ 0 s", stance_margin);
  require_setting(std::isfinite(ramp_scan_step) && ramp_scan_step > 0.0, src, "ramp_scan_step", "a time > 0 s", ramp_scan_step);
  require_setting(std::isfinite(ramp_scan_max_fraction) && ramp_scan_max_fraction > 0.0 && ramp_scan_max_fraction <= 1.0, src,
                  "ramp_scan_max_fraction", "a fraction in (0, 1]", ramp_scan_max_fraction);
  require_setting(std::isfinite(closed_loop_time) && closed_loop_time > 0.0, src, "closed_loop_time", "a time > 0 s",
                  closed_loop_time);
  require_setting(closed_loop_seeds >= 1 && closed_loop_seeds <= 10, src, "closed_loop_seeds", "an integer in [1, 10]",
                  closed_loop_seeds);
  require_setting(std::isfinite(closed_loop_margin) && closed_loop_margin >= 0.0 && closed_loop_margin < 0.5, src,
                  "closed_loop_margin", "a fraction in [0, 0.5)", closed_loop_margin);
  require_setting(search_passes >= 0 && search_passes <= 10, src, "search_passes", "an integer in [0, 10]", search_passes);
  require_setting(std::isfinite(search_factor) && search_factor > 1.0, src, "search_factor", "a factor > 1", search_factor);
  require_setting(std::isfinite(search_range) && search_range >= 1.0, src, "search_range", "a factor ≥ 1", search_range);
}

nlohmann::json EstimatorErrors::to_json() const {
  return {{"position_rmse_m", position_rmse_m},
          {"velocity_rmse_mps", velocity_rmse_mps},
          {"height_bias_m", height_bias_m},
          {"forward_speed_ratio", forward_speed_ratio}};
}

const char* EstimatorCalibrationResult::closed_loop_choice_name() const {
  return closed_loop_choice >= 0 && closed_loop_choice < static_cast<int>(closed_loop_candidates.size())
             ? closed_loop_candidates[closed_loop_choice].c_str()
             : "";
}

nlohmann::json EstimatorCalibrationResult::to_json() const {
  nlohmann::json cal;
  for (const auto& f : kEstimatorCalibrationFields)
    if (const auto& v = calibration.*f.member) cal[f.name] = *v;
  return {{"calibration", cal},
          {"compression_model", compression_model},
          {"proportional_stiffness_N_per_m", proportional_stiffness_N_per_m},
          {"stance_samples", stance_samples},
          {"mean_normal_force_N", mean_normal_force_N},
          {"mean_compression_m", mean_compression_m},
          {"stiffness_fit_r2", stiffness_fit_r2},
          {"affine_offset_m", affine_offset_m},
          {"affine_stiffness_N_per_m", affine_stiffness_N_per_m},
          {"affine_fit_r2", affine_fit_r2},
          {"run_stiffness_N_per_m", run_stiffness_N_per_m},
          {"rolling_samples", rolling_samples},
          {"rolling_fraction_fit", rolling_fraction_fit},
          {"creep_samples", creep_samples},
          {"creep_rate_fit", creep_rate_fit},
          {"creep_fit_r2", creep_fit_r2},
          {"planned_stance_s", planned_stance_s},
          {"ramp_scan_s", ramp_scan_s},
          {"ramp_scan_cost", ramp_scan_cost},
          {"settle_speed_mps", settle_speed_mps},
          {"closed_loop_position_rmse_m", closed_loop_position_rmse_m},
          {"closed_loop_candidates", closed_loop_candidates},
          {"closed_loop_choice", closed_loop_choice_name()},
          {"closed_loop_reference", closed_loop_reference >= 0 && closed_loop_reference < static_cast<int>(closed_loop_candidates.size())
                                        ? closed_loop_candidates[closed_loop_reference]
                                        : std::string()},
          {"closed_loop_seeds", closed_loop_seeds},
          {"search_evaluations", search_evaluations},
          {"fit_before", fit_before.to_json()},
          {"fit_after", fit_after.to_json()},
          {"holdout_before", holdout_before.to_json()},
          {"holdout_after", holdout_after.to_json()},
          {"wall_time_s", wall_time_s}};
}

EstimatorCalibrationResult calibrate_estimator(const std::string& mjcf, const EstimatorCalibrationOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Simulator probe(mjcf);  // the description and the time step, loaded once
  const RobotDescription robot = probe.description();
  const double dt = probe.timestep();
  const double radius = robot.foot_radius;
  const auto payload = [&](double ratio) { return std::min(ratio * robot.mass_total, robot.payload_mass_max); };
  std::vector<Recording> fit;
  int seed = 1;
  for (const double r : o.fit_payload_ratios) fit.push_back(record_trot(mjcf, payload(r), seed++, o));
  const std::vector<Recording> holdout = {record_trot(mjcf, payload(o.holdout_payload_ratio), seed++, o)};

  EstimatorCalibrationResult res;
  const KinematicInertialSettings code;  // the code defaults (Kirin's calibration)
  KinematicInertialSettings s = code;
  res.fit_before = replay_all(fit, code, robot);
  res.proportional_stiffness_N_per_m = fit_stiffness(fit, radius, o, res);
  choose_compression_model(fit, robot, o, res, s);
  res.planned_stance_s = planned_stance_time(fit, dt);
  res.settle_speed_mps = settle_speed(fit, res.planned_stance_s);
  // Two candidates from the replays: the covariance search with the code's touchdown ramp, and
  // the ramp scanned, the search, the ramp scanned again. The closed loop decides between them
  // (a replay does not feed the estimate back into the controller), with two controllers of
  // different families: a filter can suit one and not the other (kirin-light: docs/estimator.md).
  KinematicInertialSettings with_code_ramp = search_covariances(fit, s, robot, res.fit_before, o, res.search_evaluations);
  scan_trust_ramp(fit, s, robot, res.fit_before, o, res);
  s = search_covariances(fit, s, robot, res.fit_before, o, res.search_evaluations);
  scan_trust_ramp(fit, s, robot, res.fit_before, o, res);
  // The calibration the robot has (o.incumbent) is a candidate too: calibrating again never
  // installs a filter its own check finds worse than the one the robot has. A creep the stance
  // data shows (creep_fit_r2 ≥ kCreepShown) adds the scanned ramp with fractions of the fitted
  // creep: the replays cannot see it (3 s, the recording's own forces), the closed loop does.
  std::vector<std::pair<std::string, KinematicInertialSettings>> cand = {{"code_ramp", with_code_ramp}, {"scanned_ramp", s}};
  int reference = 1;  // the scanned ramp, or the incumbent when the robot has a calibration
  if (!o.incumbent.empty()) {
    KinematicInertialSettings from_map = code;
    locomotion::apply_calibration(o.incumbent, from_map);
    reference = static_cast<int>(cand.size());
    cand.emplace_back("incumbent", from_map);
  }
  if (res.creep_fit_r2 >= kCreepShown)
    for (const auto& [name, fraction] : kCreepFractions) {
      KinematicInertialSettings t = s;
      t.foot_creep_rate = fraction * res.creep_rate_fit;
      cand.emplace_back(name, t);
    }
  choose_in_closed_loop(mjcf, o, payload, cand, reference, res);
  s = cand[res.closed_loop_choice].second;
  res.fit_after = replay_all(fit, s, robot);
  res.holdout_before = replay_all(holdout, code, robot);
  res.holdout_after = replay_all(holdout, s, robot);
  res.calibration = calibration_of(s);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pinnpc::experiments
