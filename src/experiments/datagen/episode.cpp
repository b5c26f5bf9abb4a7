#include "experiments/datagen/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>

#include "common/error.hpp"
#include "control/identify_only_controller.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/setup.hpp"
#include "experiments/datagen/force_dither.hpp"
#include "closed_loop/loop.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::experiments {

namespace {

using control::PayloadKnowledge;

sim::PayloadSpec to_spec(const PayloadConfig& p) {
  sim::PayloadSpec s;
  s.mass_kg = p.mass_kg;
  s.com_offset_B = p.com_offset_B;
  return s;
}

// What the identification phase gives the trot: the payload estimate (the truth with the
// oracle), or a fall.
struct IdentificationPhase {
  bool fell = false;
  double fell_time_s = -1.0;
  dynamics::PayloadEstimate estimate;
};

// The OPI standing phase (identification.method identified) until the identifier is done or
// max_time + 1 s; with the oracle nothing runs.
IdentificationPhase identification_phase(const DatagenConfig& c, const InstanceDraw& d, sim::Simulator& simulator,
                                         const std::function<void(double)>& report) {
  IdentificationPhase ph;
  ph.estimate = {d.payload.mass_kg, d.payload.com_offset_B};
  if (c.identification.method != PayloadKnowledge::identified) return ph;
  const RobotDescription& robot = simulator.description();
  IdentificationConfig phase;
  phase.max_time = c.identification.max_time;
  const double gait_period = c.gaits.at(static_cast<std::size_t>(d.gait)).period;
  control::IdentifyOnlyController ident(
      robot, identification_settings(phase, gait_period, c.payload.com_offset_z_m, robot));
  closed_loop::FallCriteria fall = c.fall;
  fall.reference_height_m = robot.stand_height;
  const double dt = simulator.timestep();
  const long max_ticks = std::lround((c.identification.max_time + 1.0) / dt);
  const closed_loop::LoopResult loop =
      closed_loop::run_loop(simulator, ident, static_cast<double>(max_ticks) * dt, fall, [&](closed_loop::LoopTick& tick) {
        if (tick.k % 100 == 0) report(tick.m.t);
        return ident.done() ? closed_loop::LoopControl::step_and_stop : closed_loop::LoopControl::next;
      });
  ph.fell = loop.fell;
  ph.fell_time_s = loop.fell_time_s;
  ph.estimate = ident.payload();
  return ph;
}

// The scenario of the trot phase: the draw's commands, the config's controller and gait.
Scenario trot_scenario(const DatagenConfig& c, const InstanceDraw& d) {
  Scenario sc;
  sc.file = c.file;
  sc.robot = c.robot_path;
  sc.controller.name = c.controller.name;
  sc.controller.mass_model = c.controller.mass_model == PayloadKnowledge::none ? ControllerConfig::MassModel::Nominal
                                                                               : ControllerConfig::MassModel::True;
  sc.duration = c.duration;
  sc.seed = static_cast<int>(c.seed);
  sc.payload = d.payload;
  sc.identification.enabled = false;
  sc.estimator = "ground_truth";  // the datasets were generated on the base truth (docs/data.md)
  sc.reference.speed = d.speed;
  sc.reference.height = d.height;
  sc.reference.pitch = d.pitch;
  sc.reference.roll = 0.0;
  sc.reference.yaw = d.yaw0;
  sc.reference.speed_changes = d.speed_changes;
  sc.gait = c.gaits.at(static_cast<std::size_t>(d.gait));
  return sc;
}

// The record of the trot phase: samples at the sample rate from the first tracking tick,
// interval means of what acted between them, the force dither and its statistics.
class TrotRecorder {
 public:
  TrotRecorder(const DatagenConfig& c, const InstanceDraw& d, const sim::Simulator& simulator,
               const IdentificationPhase& ph, InstanceOutcome& out)
      : c_(c),
        d_(d),
        robot_(simulator.description()),
        srb_(dynamics::srb_params_from_robot(robot_), robot_.model_file),
        ph_(ph),
        out_(out),
        r_(out.record) {
    const double dt = simulator.timestep();
    decim_ = static_cast<int>(std::lround(1.0 / (c.sample_rate * dt)));
    n_ = static_cast<std::size_t>(std::lround(c.duration * c.sample_rate));
    record_ticks_ = static_cast<long>(n_) * decim_;
    r_.index = d.index;
    r_.seed = d.seed;
    r_.attempt = d.attempt;
    r_.payload_mass_kg = d.payload.mass_kg;
    r_.payload_com_offset_m = d.payload.com_offset_B;
    r_.mass_est_kg = ph.estimate.mass_kg;
    r_.offset_est_m = ph.estimate.p_BP_B;
    r_.identification_time_s = simulator.time();
    r_.yaw0_rad = d.yaw0;
    r_.speed_mps = d.speed;
    r_.height_m = d.height;
    r_.pitch_rad = d.pitch;
    if (c.gaits.size() > 1) r_.gait = c.gaits.at(static_cast<std::size_t>(d.gait)).type;
    r_.resize(n_);
    // The force dither (off: nothing below changes what is recorded or applied).
    const ForceDitherConfig& fdc = c.excitation.force_dither;
    if (fdc.enabled()) {
      dither_.emplace(fdc, dt);
      dither_->reset(dither_seed(c, d.index, d.attempt));
      out.u_dither.assign(12 * n_, 0.0);
      dithered_ticks_.assign(kNumLegs * n_, 0);
    }
  }

  long record_ticks() const { return record_ticks_; }
  int decimation() const { return decim_; }

  // The first tracking tick (time t): the record starts, the pushes become simulator events.
  void start(double t, sim::Simulator& simulator) {
    r_.record_start_s = t;
    for (pinn::PushRecord p : d_.pushes) {
      p.time_s += t;
      r_.pushes.push_back(p);
    }
    std::vector<sim::PushEvent> events;
    for (const pinn::PushRecord& p : r_.pushes) events.push_back({p.time_s, p.duration_s, p.force_W});
    simulator.set_events(std::move(events), {});
  }

  // At record tick rel ≥ 1: what acted over the step that just ended (m's acceleration-stage
  // quantities) belongs to the interval of the step's start tick.
  void add_step(long rel, const RobotMeasurement& m) {
    const std::size_t k = static_cast<std::size_t>((rel - 1) / decim_);
    for (int l = 0; l < kNumLegs; ++l)
      for (int a = 0; a < 3; ++a) r_.F_meas[12 * k + 3 * l + a] += m.F_contact_W[l][a] / decim_;
    for (int i = 0; i < 12; ++i) r_.tau[12 * k + i] += m.tau[i] / decim_;
  }

  // Sample k at m.t.
  void sample(std::size_t k, const RobotMeasurement& m, const State& x, const control::ControllerTelemetry& tel) {
    r_.t[k] = m.t;
    const Vec3 rpy = x.segment<3>(sx::theta);
    for (int i = 0; i < 12; ++i) {
      r_.x[12 * k + i] = x[i];
      r_.x_ref[12 * k + i] = tel.x_ref[i];
      r_.q[12 * k + i] = m.q[i];
      r_.qd[12 * k + i] = m.qd[i];
    }
    for (int l = 0; l < kNumLegs; ++l) {
      Vec3 foot = m.p_WF[l];
      foot.z() -= robot_.foot_radius;  // contact point under the sphere centre
      const Vec3 rc = foot - m.p_WB;
      for (int a = 0; a < 3; ++a) r_.r_c[12 * k + 3 * l + a] = rc[a];
      r_.contact[4 * k + l] = m.contact[l] ? 1 : 0;
      r_.stance[4 * k + l] = tel.stance[l] ? 1 : 0;
    }
    const dynamics::Payload w_est = srb_.payload_params(rpy, ph_.estimate);
    const dynamics::Payload w_true = srb_.payload_params(rpy, {d_.payload.mass_kg, d_.payload.com_offset_B});
    for (int i = 0; i < 4; ++i) {
      r_.w_est[4 * k + i] = w_est[i];
      r_.w_true[4 * k + i] = w_true[i];
    }
  }

  // The command of a record tick in interval k: the dither added to tau (if on), u_cmd's mean.
  void command(std::size_t k, const RobotMeasurement& m, const control::ControllerTelemetry& tel, Vec12& tau) {
    if (!dither_) {
      for (int i = 0; i < 12; ++i) r_.u_cmd[12 * k + i] += tel.u_cmd[i] / decim_;
      return;
    }
    // d acts on the legs the controller has in stance and that touch the ground, through
    // the leg controller's stance law τ = −J_Fᵀ F (F on the robot), then the same effort
    // limits. The other legs get none (their d is recorded as 0).
    dither_->step(d_W_);
    for (int l = 0; l < kNumLegs; ++l) {
      if (!(tel.stance[l] && m.contact[l])) {
        d_W_.segment<3>(3 * l).setZero();
        continue;
      }
      const Vec3 lim = robot_.effort_limit.segment<3>(kJointsPerLeg * l);
      const Vec3 want = tau.segment<3>(kJointsPerLeg * l) - m.J_F[l].transpose() * d_W_.segment<3>(3 * l);
      const Vec3 applied = want.cwiseMax(-lim).cwiseMin(lim);
      if (applied != want) ++out_.dither.saturated_ticks;
      ++out_.dither.ticks;
      tau.segment<3>(kJointsPerLeg * l) = applied;
      ++dithered_ticks_[kNumLegs * k + l];
    }
    for (int i = 0; i < 12; ++i) {
      r_.u_cmd[12 * k + i] += (tel.u_cmd[i] + d_W_[i]) / decim_;
      out_.u_dither[12 * k + i] += d_W_[i] / decim_;
    }
  }

  // The dither's share of the command, over the intervals dithered throughout.
  void dither_statistics() {
    if (!dither_) return;
    for (int l = 0; l < kNumLegs; ++l) leg_dither_statistics(l);
  }

 private:
  bool full(std::size_t k, int l) const { return dithered_ticks_[kNumLegs * k + l] == decim_; }
  Vec3 dither_of(std::size_t k, int l) const { return Vec3(Eigen::Map<const Vec3>(&out_.u_dither[12 * k + 3 * l])); }
  Vec3 own_of(std::size_t k, int l) const {
    return Vec3(Eigen::Map<const Vec3>(&r_.u_cmd[12 * k + 3 * l]) - dither_of(k, l));
  }

  // Deviations from this leg's means over the instance (the payload and the leg's share of
  // the weight set the mean force; the variation is what the data show about ∂x/∂u).
  void leg_dither_statistics(int l) {
    DitherStats& ds = out_.dither;
    std::int64_t count = 0;
    Vec3 mean_d = Vec3::Zero(), mean_c = Vec3::Zero();
    for (std::size_t k = 0; k < n_; ++k)
      if (full(k, l)) {
        ++count;
        mean_d += dither_of(k, l);
        mean_c += own_of(k, l);
      }
    if (count == 0) return;
    mean_d /= static_cast<double>(count);
    mean_c /= static_cast<double>(count);
    for (std::size_t k = 0; k < n_; ++k) {
      if (!full(k, l)) continue;
      const Vec3 dk = dither_of(k, l), ck = own_of(k, l);
      ++ds.intervals;
      ds.m2_d += (dk - mean_d).cwiseAbs2();
      ds.m2_c += (ck - mean_c).cwiseAbs2();
      ds.m2_cd += (ck - mean_c).cwiseProduct(dk - mean_d);
      if (k > 0 && full(k - 1, l)) {
        ++ds.changes;
        ds.sum_dd2 += (dk - dither_of(k - 1, l)).cwiseAbs2();
        ds.sum_dc2 += (ck - own_of(k - 1, l)).cwiseAbs2();
      }
    }
  }

  const DatagenConfig& c_;
  const InstanceDraw& d_;
  const RobotDescription& robot_;
  const dynamics::SrbModel srb_;
  const IdentificationPhase& ph_;
  InstanceOutcome& out_;
  pinn::InstanceRecord& r_;
  int decim_ = 1;
  std::size_t n_ = 0;
  long record_ticks_ = 0;
  std::optional<ForceDither> dither_;
  std::vector<std::uint8_t> dithered_ticks_;  // (n × 4) ticks of each interval with the dither applied per leg
  Input d_W_ = Input::Zero();
};

}  // namespace

InstanceOutcome simulate_instance(const DatagenConfig& c, const InstanceDraw& d, sim::Simulator& simulator,
                                  const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  InstanceOutcome out;
  simulator.set_events({}, {});
  simulator.set_payload(to_spec(d.payload));
  simulator.reset_standing(d.yaw0);
  const double dt = simulator.timestep();
  const double expected_time =
      (c.identification.method == PayloadKnowledge::identified ? c.identification.max_time : 0.0) + c.duration + 0.5;
  const auto report = [&](double t) {
    if (progress) progress(std::min(0.99, t / expected_time));
  };
  const auto finish = [&](bool fell, double time_s, const char* phase) {
    out.fell = fell;
    if (fell) {
      out.fell_time_s = time_s;
      out.fell_phase = phase;
    }
    out.sim_time_s = simulator.time();
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return out;
  };

  const IdentificationPhase ph = identification_phase(c, d, simulator, report);
  if (ph.fell) return finish(true, ph.fell_time_s, "identification");

  sim::PayloadSpec model_payload = to_spec(d.payload);
  if (c.controller.mass_model == PayloadKnowledge::identified) {
    model_payload.mass_kg = ph.estimate.mass_kg;
    model_payload.com_offset_B = ph.estimate.p_BP_B;
  }
  const std::unique_ptr<control::Controller> controller =
      make_controller(trot_scenario(c, d), simulator.description(), model_payload, c.controller.defaults);
  TrotRecorder rec(c, d, simulator, ph, out);
  closed_loop::FallCriteria fall = c.fall;
  fall.reference_height_m = d.height;
  locomotion::GroundTruthEstimator truth(true);
  truth.reset(simulator.measure());
  const long wait_ticks = std::lround(c.start_timeout / dt);
  const int decim = rec.decimation();
  long j0 = -1;  // tick of sample 0
  // The loop ends (step_and_stop) after the last record tick, at most wait_ticks + record_ticks.
  const double bound_s = static_cast<double>(wait_ticks + rec.record_ticks() + 1) * dt;
  const closed_loop::LoopResult loop = closed_loop::run_loop(simulator, *controller, bound_s, fall, [&](closed_loop::LoopTick& tick) {
    if (tick.fell) return closed_loop::LoopControl::stop;
    const RobotMeasurement& m = tick.m;
    truth.update(m);
    if (j0 >= 0 && tick.k - j0 >= 1) rec.add_step(tick.k - j0, m);
    if (j0 < 0 && tick.telemetry.tracking) {
      j0 = tick.k;
      rec.start(m.t, simulator);
    }
    if (j0 < 0 && tick.k >= wait_ticks)
      throw InputError(c.file, "controller", "expected '" + c.controller.name + "' to start tracking within " +
                                                 format_value(c.start_timeout) + " s (start_timeout), it did not");
    if (j0 < 0) return closed_loop::LoopControl::next;
    const long q = tick.k - j0;
    const auto k = static_cast<std::size_t>(q / decim);
    if (q % decim == 0) {
      rec.sample(k, m, truth.state(), tick.telemetry);
      if (k % 100 == 0) report(m.t);
    }
    rec.command(k, m, tick.telemetry, tick.tau);
    return q + 1 == rec.record_ticks() ? closed_loop::LoopControl::step_and_stop : closed_loop::LoopControl::next;
  });
  if (loop.fell) return finish(true, loop.fell_time_s, "locomotion");
  if (!loop.stopped) throw std::logic_error("datagen: the record did not complete within its tick bound");
  rec.add_step(rec.record_ticks(), simulator.measure());
  rec.dither_statistics();
  return finish(false, -1.0, "");
}


void DitherStats::add(const DitherStats& o) {
  intervals += o.intervals;
  m2_d += o.m2_d;
  m2_c += o.m2_c;
  m2_cd += o.m2_cd;
  changes += o.changes;
  sum_dd2 += o.sum_dd2;
  sum_dc2 += o.sum_dc2;
  ticks += o.ticks;
  saturated_ticks += o.saturated_ticks;
}

nlohmann::json DitherStats::to_json() const {
  const auto arr = [](const Vec3& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  const double n = std::max<double>(1.0, static_cast<double>(intervals));
  const double nc = std::max<double>(1.0, static_cast<double>(changes));
  const Vec3 var_d = m2_d / n, var_c = m2_c / n, cov = m2_cd / n;
  const Vec3 var_u = (var_c + var_d + 2.0 * cov).cwiseMax(0.0);
  Vec3 share = Vec3::Zero(), corr = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (var_u[a] > 0.0) share[a] = var_d[a] / var_u[a];
    if (var_c[a] > 0.0 && var_d[a] > 0.0) corr[a] = cov[a] / std::sqrt(var_c[a] * var_d[a]);
  }
  return {{"intervals", intervals},
          {"sigma_dither_N", arr(var_d.cwiseSqrt())},
          {"sigma_controller_N", arr(var_c.cwiseSqrt())},
          {"sigma_command_N", arr(var_u.cwiseSqrt())},
          {"correlation", arr(corr)},
          {"variance_share", arr(share)},
          {"rms_change_dither_N", arr((sum_dd2 / nc).cwiseSqrt())},
          {"rms_change_controller_N", arr((sum_dc2 / nc).cwiseSqrt())},
          {"saturated_fraction", ticks > 0 ? static_cast<double>(saturated_ticks) / static_cast<double>(ticks) : 0.0}};
}
}  // namespace pinnpc::experiments
