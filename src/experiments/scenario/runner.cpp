#include "experiments/scenario/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/robot_description.hpp"
#include "common/rotation.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/setup.hpp"
#include "experiments/scenario/csv.hpp"
#include "closed_loop/loop.hpp"
#include "experiments/scenario/metrics.hpp"
#include "mpc/mpc.hpp"
#include "mpc/qp_log.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace {

constexpr const char* kJointNames[12] = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                         "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
constexpr const char* kStateNames[12] = {"px", "py", "pz", "roll", "pitch", "yaw",
                                         "vx", "vy", "vz", "wx", "wy", "wz"};

// log.csv's columns in order (docs/outputs.md); log_columns() keeps them.
std::vector<std::string> make_log_columns() {
  std::vector<std::string> c = {"t", "tracking"};
  for (auto n : kStateNames) c.emplace_back(n);
  for (auto n : kStateNames) c.push_back(std::string("ref_") + n);
  for (auto n : kJointNames) c.push_back(std::string("tau_") + n);
  for (const char* kind : {"Fcmd_", "Ftrue_"})
    for (int l = 0; l < 4; ++l)
      for (char a : {'x', 'y', 'z'}) c.push_back(kind + std::string(kLegNames[l]) + '_' + a);
  for (const char* kind : {"contact_", "stance_"})
    for (int l = 0; l < 4; ++l) c.push_back(kind + std::string(kLegNames[l]));
  for (const char* n : {"mass_est", "offset_est_x", "offset_est_y", "offset_est_z", "mass_true", "mpc_ms", "est_px",
                        "est_py", "est_pz", "est_vx", "est_vy", "est_vz", "offset_true_x", "offset_true_y",
                        "offset_true_z"})
    c.emplace_back(n);
  return c;
}

std::string log_header() {
  std::string h;
  for (const std::string& c : log_columns()) h += (h.empty() ? "" : ",") + c;
  return h;
}

// The log row of one tick.
LogRow log_row(const RobotMeasurement& m, const State& x, const control::ControllerTelemetry& tel,
                                     const Vec12& tau, const sim::PayloadSpec& payload) {
  LogRow row{};
  int c = 0;
  row[c++] = m.t;
  row[c++] = tel.tracking ? 1.0 : 0.0;
  for (int i = 0; i < 12; ++i) row[c++] = x[i];
  for (int i = 0; i < 12; ++i) row[c++] = tel.x_ref[i];
  for (int i = 0; i < 12; ++i) row[c++] = tau[i];
  for (int i = 0; i < 12; ++i) row[c++] = tel.u_cmd[i];
  for (int l = 0; l < 4; ++l)
    for (int a = 0; a < 3; ++a) row[c++] = m.F_contact_W[l][a];
  for (int l = 0; l < 4; ++l) row[c++] = m.contact[l] ? 1.0 : 0.0;
  for (int l = 0; l < 4; ++l) row[c++] = tel.stance[l] ? 1.0 : 0.0;
  row[c++] = tel.mass_est_kg;
  for (int a = 0; a < 3; ++a) row[c++] = tel.offset_est_m[a];
  row[c++] = payload.mass_kg;
  row[c++] = tel.mpc_ms;
  for (int i = 0; i < 3; ++i) row[c++] = tel.x(sx::p + i);
  for (int i = 0; i < 3; ++i) row[c++] = tel.x(sx::v + i);
  for (int a = 0; a < 3; ++a) row[c++] = payload.com_offset_B[a];
  return row;
}

// metrics.json's `video` block (docs/outputs.md).
nlohmann::json video_metrics(const sim::VideoRecorder& video, const RunOptions& opt) {
  const sim::VideoStats& st = video.stats();
  nlohmann::json j;
  j["frames"] = video.frames();
  j["fps"] = opt.video.encoder.fps;
  j["width_px"] = opt.video.encoder.width;
  j["height_px"] = opt.video.encoder.height;
  j["render_ms"] = to_json(timing_stats(st.render_ms));
  j["write_ms"] = to_json(timing_stats(st.write_ms));
  j["finish_ms"] = st.finish_ms;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(opt.video_path, ec);
  j["file_bytes"] = ec ? nlohmann::json(nullptr) : nlohmann::json(bytes);
  return j;
}

}  // namespace

const std::vector<std::string>& log_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = make_log_columns();
    if (c.size() != static_cast<std::size_t>(kLogColumns)) throw std::logic_error("log_columns: wrong count");
    return c;
  }();
  return columns;
}

void RunOptions::validate() const {
  if (!(log_rate_hz > 0.0 && log_rate_hz <= 1000.0))
    throw InputError("", "--log-rate", "expected a rate in (0, 1000] Hz, got " + std::to_string(log_rate_hz));
  if (!video_path.empty()) video.validate();
}

namespace {

// metrics.json `adaptation` (docs/outputs.md): the online adaptation's update times over the run
// and, over the trot, the mean norms of the correction in use and the monitor's mean squares.
struct AdaptationStats {
  bool enabled = false;
  std::vector<double> update_ms;
  double linear_sum = 0.0, angular_sum = 0.0, model_ms_sum = 0.0, adapted_ms_sum = 0.0;
  long samples = 0;

  void start(long steps) {
    enabled = true;
    update_ms.reserve(static_cast<std::size_t>(steps / 5 + 1));
  }
  void add(const control::ControllerTelemetry& tel) {
    if (!enabled) return;
    if (tel.adaptation_ms >= 0.0) update_ms.push_back(tel.adaptation_ms);
    if (!tel.tracking) return;
    linear_sum += tel.accel_residual.head<3>().norm();
    angular_sum += tel.accel_residual.tail<3>().norm();
    model_ms_sum += tel.adaptation_model_rms * tel.adaptation_model_rms;
    adapted_ms_sum += tel.adaptation_adapted_rms * tel.adaptation_adapted_rms;
    ++samples;
  }
  nlohmann::json to_json(const std::string& type, const control::ControllerTelemetry& last) const {
    const double n = static_cast<double>(std::max(1L, samples));
    return {{"type", type},
            {"updates_ms", experiments::to_json(timing_stats(update_ms))},
            {"resets", last.adaptation_resets},
            {"residual_linear_mean_mps2", linear_sum / n},
            {"residual_angular_mean_radps2", angular_sum / n},
            // the monitor's RMS of the one-step residual acceleration (6 components), the model's
            // and after the correction, over the trot
            {"model_residual_rms", std::sqrt(model_ms_sum / n)},
            {"adapted_residual_rms", std::sqrt(adapted_ms_sum / n)},
            {"residual_final", std::vector<double>(last.accel_residual.data(), last.accel_residual.data() + 6)}};
  }
};

// What the runner gathers over the ticks: tracking (over the tracked phase and the whole
// run), motor saturation, the estimator's errors, MPC and adaptation timings, the deepest
// foot penetration and the log rows.
struct RunRecord {
  TrackingMetrics tracking, all;
  MotorSaturation saturation_tracked, saturation_all;  // over the tracked phase, over the run
  EstimatorMetrics estimator;  // the controller's estimate (telemetry x) against the truth
  std::vector<double> mpc_ms;
  std::array<long, 8> mpc_status{};  // MPC updates per mpc::MpcStatus of their last solve
  std::array<long, 3> force_qp{};    // stance-force QP solves per path (telemetry force_qp_path)
  AdaptationStats adaptation;  // opi-pinnpc's online adaptation, when it has one
  double max_penetration = 0.0;
  std::vector<LogRow> log;
  long log_every = 1;  // ticks between log rows

  RunRecord(const Scenario& sc, long steps, long every) : log_every(every) {
    log.reserve(static_cast<std::size_t>(steps / log_every + 2));
    mpc_ms.reserve(static_cast<std::size_t>(steps / 5 + 1));
    if (sc.controller.adaptation != "none") adaptation.start(steps);
  }

  void add(const closed_loop::LoopTick& tick, const sim::Simulator& simulator, const Vec12& effort_limit) {
    const RobotMeasurement& m = tick.m;
    const control::ControllerTelemetry& tel = tick.telemetry;
    const State x = closed_loop::truth_state(m);
    all.add(x, tel.x_ref);
    saturation_all.add(tick.tau, effort_limit, tel.stance, tel.effort_ratio, tel.effort_bound_share);
    if (tel.tracking) {
      tracking.add(x, tel.x_ref);
      estimator.add(tel.x, x);
      saturation_tracked.add(tick.tau, effort_limit, tel.stance, tel.effort_ratio, tel.effort_bound_share);
    }
    if (tel.mpc_ms >= 0.0) mpc_ms.push_back(tel.mpc_ms);
    if (tel.mpc_ms >= 0.0 && tel.mpc_status >= 0 && tel.mpc_status < static_cast<int>(mpc_status.size()))
      ++mpc_status[static_cast<std::size_t>(tel.mpc_status)];
    if (tel.force_qp_path >= 0 && tel.force_qp_path < static_cast<int>(force_qp.size()))
      ++force_qp[static_cast<std::size_t>(tel.force_qp_path)];
    adaptation.add(tel);
    max_penetration = std::max(max_penetration, simulator.max_foot_penetration());
    if (tick.k % log_every == 0) log.push_back(log_row(m, x, tel, tick.tau, simulator.payload()));
  }
};

// metrics.json `mpc_solves`: the MPC updates by the status of their solve, and `fallback`: those
// not usable, where the controller applied the last usable plan shifted (control/mpc_horizon.hpp).
nlohmann::json mpc_solves_json(const std::array<long, 8>& counts) {
  nlohmann::json j;
  long fallback = 0;
  for (std::size_t s = 1; s < counts.size(); ++s) {
    const auto st = static_cast<mpc::MpcStatus>(s);
    j[std::string(mpc::mpc_status_name(st))] = counts[s];
    if (!mpc::usable(st)) fallback += counts[s];
  }
  j["fallback"] = fallback;
  return j;
}

// metrics.json `force_qp_solves`: the stance-force QP's solves by path (control/stance_force_qp.hpp).
nlohmann::json force_qp_json(const std::array<long, 3>& counts) {
  return {{"active_set", counts[0]}, {"admm_fallback", counts[1]}, {"failed", counts[2]}};
}

// metrics.json's `loop_profile_us`: the loop's stages per tick, mean µs (closed_loop::LoopProfile).
nlohmann::json loop_profile_json(const closed_loop::LoopResult& loop) {
  const closed_loop::LoopProfile& p = loop.profile;
  const double per_tick = loop.ticks > 0 ? 1e6 / static_cast<double>(loop.ticks) : 0.0;
  return {{"ticks", loop.ticks},
          {"simulator_measure", per_tick * p.measure_s},
          {"simulator_step", per_tick * p.step_s},
          {"controller", per_tick * p.controller_s},
          {"estimator", per_tick * p.estimator_s},
          {"mpc", per_tick * p.mpc_s},
          {"controller_other", per_tick * std::max(0.0, p.controller_s - p.estimator_s - p.mpc_s)},
          {"observer", per_tick * p.observer_s},
          {"total", per_tick * (p.measure_s + p.step_s + p.controller_s + p.observer_s)}};
}

// metrics.json's figures of the run but the controller's own blocks (docs/outputs.md).
nlohmann::json run_metrics(const Scenario& sc, const RobotDescription& robot, const RunRecord& rec,
                           const closed_loop::LoopResult& loop, const RunResult& r) {
  const bool fell = loop.fell;
  const double fell_time = loop.fell_time_s;
  const double wall = r.wall_time;
  const TrackingMetrics& tm = rec.tracking.count() > 0 ? rec.tracking : rec.all;
  const EstimatorMetrics& estimator = rec.estimator;
  nlohmann::json j;
  j["fell"] = fell;
  j["fell_time_s"] = fell ? nlohmann::json(fell_time) : nlohmann::json(nullptr);
  j["rmse_position_m"] = tm.rmse_position();
  j["rmse_orientation_rad"] = tm.rmse_orientation();
  j["rmse_xyz_m"] = to_json(tm.rmse_xyz());
  j["rmse_rpy_rad"] = to_json(tm.rmse_rpy());
  j["max_position_error_m"] = tm.max_position_error();
  // Stayed up but wandered off its reference (common/robot_description.hpp default_lost_tracking_m).
  j["lost_tracking_m"] = default_lost_tracking_m(robot);
  j["lost_tracking"] = lost_tracking(fell, tm.max_position_error(), j["lost_tracking_m"].get<double>());
  j["tracked_samples"] = tm.count();
  j["estimator_rmse_position_m"] = estimator.count() > 0 ? nlohmann::json(estimator.rmse_position()) : nlohmann::json(nullptr);
  j["estimator_rmse_velocity_mps"] = estimator.count() > 0 ? nlohmann::json(estimator.rmse_velocity()) : nlohmann::json(nullptr);
  j["estimator_rmse_orientation_rad"] =
      estimator.count() > 0 ? nlohmann::json(estimator.rmse_orientation()) : nlohmann::json(nullptr);
  j["realtime_factor"] = wall > 0.0 ? r.sim_time / wall : 0.0;
  j["sim_time_s"] = r.sim_time;
  j["wall_time_s"] = wall;
  j["mpc_ms"] = to_json(timing_stats(rec.mpc_ms));
  j["loop_profile_us"] = loop_profile_json(loop);
  j["mpc_solves"] = mpc_solves_json(rec.mpc_status);
  j["force_qp_solves"] = force_qp_json(rec.force_qp);
  j["max_foot_penetration_m"] = rec.max_penetration;
  j["motor_saturation"] = (rec.tracking.count() > 0 ? rec.saturation_tracked : rec.saturation_all).to_json();
  j["payload_mass_kg"] = sc.payload.mass_kg;
  j["payload_com_offset_m"] = to_json(sc.payload.com_offset_B);
  return j;
}

// The log of the MPC's QPs (--record-qps) attached to the controller, or none.
std::unique_ptr<mpc::QpLog> qp_recorder(const Scenario& sc, const RunOptions& opt, control::Controller& controller) {
  if (opt.record_qps_path.empty()) return nullptr;
  auto log = std::make_unique<mpc::QpLog>();
  log->source = sc.file + " (" + sc.controller.name + ")";
  if (!controller.record_mpc_qps(log.get()))
    throw InputError("", "--record-qps",
                     "expected a controller with an MPC (cmpc, opi-pinnpc or l1-mpc), got " + sc.controller.name);
  return log;
}

}  // namespace

RunResult run_scenario(const Scenario& sc, const RunOptions& opt) {
  opt.validate();
  sim::Simulator simulator(sc.robot, sim_settings(sc));
  prepare_simulator(sc, simulator);
  std::unique_ptr<control::Controller> controller =
      make_controller(sc, simulator.description(), payload_spec(sc.payload));
  std::unique_ptr<mpc::QpLog> qp_log = qp_recorder(sc, opt, *controller);

  const double dt = simulator.timestep();
  const auto steps = static_cast<long>(std::llround(sc.duration / dt));
  RunRecord rec(sc, steps, std::max(1L, std::lround(1.0 / (opt.log_rate_hz * dt))));
  const Vec12 effort_limit = simulator.description().effort_limit;
  closed_loop::FallCriteria fall = opt.fall;
  fall.reference_height_m = sc.reference.height;
  std::unique_ptr<sim::VideoRecorder> video;
  if (!opt.video_path.empty()) video = std::make_unique<sim::VideoRecorder>(simulator, opt.video_path, opt.video);

  const auto t0 = std::chrono::steady_clock::now();
  const closed_loop::LoopResult loop = closed_loop::run_loop(simulator, *controller, sc.duration, fall, [&](closed_loop::LoopTick& tick) {
    rec.add(tick, simulator, effort_limit);
    if (video) video->record_if_due();
    return closed_loop::LoopControl::next;
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (video) video->finish();

  RunResult r;
  r.fell = loop.fell;
  r.sim_time = loop.ticks * dt;
  r.wall_time = wall;
  r.metrics = run_metrics(sc, simulator.description(), rec, loop, r);
  nlohmann::json& j = r.metrics;
  const control::ControllerTelemetry& tel = controller->telemetry();
  if (rec.adaptation.enabled) j["adaptation"] = rec.adaptation.to_json(sc.controller.adaptation, tel);
  if (controller->identifies_payload() && sc.identification.enabled)
    j["identification"] = identification_metrics(simulator.payload(), tel);
  if (video) j["video"] = video_metrics(*video, opt);
  if (qp_log) {
    qp_log->write(opt.record_qps_path);
    j["qp_log"] = {{"file", opt.record_qps_path}, {"solves", qp_log->size()}};
  }

  if (!opt.out_dir.empty()) {
    const std::filesystem::path out(opt.out_dir);
    write_files_atomic({{out / "log.csv", csv_text(log_header(), rec.log)}, {out / "metrics.json", j.dump(2) + "\n"}});
  }
  r.log = std::move(rec.log);
  return r;
}

}  // namespace pinnpc::experiments
