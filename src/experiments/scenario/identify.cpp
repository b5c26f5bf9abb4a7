#include "experiments/scenario/identify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "common/file_util.hpp"
#include "common/rotation.hpp"
#include "control/identify_only_controller.hpp"
#include "control/robot_scale.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/scenario/csv.hpp"
#include "closed_loop/loop.hpp"
#include "experiments/scenario/metrics.hpp"

namespace pinnpc::experiments {

namespace {

// One row of identification.csv (docs/ident.md).
constexpr int kCols = 1 + 2 + 3 + 3 + 3 + 3 + 1 + 2;

std::string csv_header() {
  return "t,mass_est,mass_true,p_est_x,p_est_y,p_est_z,p_true_x,p_true_y,p_true_z,"
         "offset_est_x,offset_est_y,offset_est_z,offset_true_x,offset_true_y,offset_true_z,e,settled,done";
}

}  // namespace

IdentifyResult run_identification(const Scenario& sc, const IdentifyOptions& opt) {
  sim::Simulator simulator(sc.robot, sim_settings(sc));
  prepare_simulator(sc, simulator);
  const RobotDescription& robot = simulator.description();
  const control::OpiStandSettings settings = identification_settings(sc, robot);
  control::IdentifyOnlyController controller(robot, settings);
  const dynamics::SrbModel srb(dynamics::srb_params_from_robot(robot), robot.model_file);

  const double dt = simulator.timestep();
  const auto max_steps = static_cast<long>(std::llround(settings.ident.max_time / dt)) + 1;
  std::vector<std::array<double, kCols>> rows;
  rows.reserve(static_cast<std::size_t>(max_steps));
  // The runner's fall criteria without the tilt check, against the standing height.
  closed_loop::FallCriteria fall;
  fall.reference_height_m = robot.stand_height;
  fall.max_tilt_rad = std::numeric_limits<double>::infinity();

  const auto t0 = std::chrono::steady_clock::now();
  const double duration = static_cast<double>(max_steps) * dt;
  const closed_loop::LoopResult loop = closed_loop::run_loop(simulator, controller, duration, fall, [&](closed_loop::LoopTick& tick) {
    const RobotMeasurement& m = tick.m;
    const control::ControllerTelemetry& tel = tick.telemetry;
    const sim::PayloadSpec& truth = simulator.payload();
    const Vec3 rpy = rpy_from_quat(m.quat_WB);
    const Vec3 p_true = srb.payload_params(rpy, {truth.mass_kg, truth.com_offset_B}).tail<3>();
    std::array<double, kCols> r{};
    int c = 0;
    r[c++] = m.t;
    r[c++] = tel.mass_est_kg;
    r[c++] = truth.mass_kg;
    for (int a = 0; a < 3; ++a) r[c++] = tel.p_est[a];
    for (int a = 0; a < 3; ++a) r[c++] = p_true[a];
    for (int a = 0; a < 3; ++a) r[c++] = tel.offset_est_m[a];
    for (int a = 0; a < 3; ++a) r[c++] = truth.com_offset_B[a];
    r[c++] = controller.identifier().e();
    r[c++] = controller.identifier().settled() ? 1.0 : 0.0;
    r[c++] = controller.done() ? 1.0 : 0.0;
    rows.push_back(r);
    return controller.done() ? closed_loop::LoopControl::stop : closed_loop::LoopControl::next;
  });
  const bool fell = loop.fell;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  IdentifyResult res;
  res.sim_time = simulator.time();
  res.wall_time = wall;
  nlohmann::json& j = res.metrics;
  j["identification"] = identification_metrics(simulator.payload(), controller.telemetry());
  j["identification"]["phase_end_s"] = controller.identifier().done_time() >= 0.0
                                           ? nlohmann::json(controller.identifier().done_time())
                                           : nlohmann::json(nullptr);
  j["identification"]["p_est"] = to_json(controller.telemetry().p_est);
  j["identification"]["e_final_nm"] = std::isfinite(controller.identifier().e())
                                          ? nlohmann::json(controller.identifier().e())
                                          : nlohmann::json(nullptr);
  j["fell"] = fell;
  j["sim_time_s"] = res.sim_time;
  j["wall_time_s"] = wall;
  j["realtime_factor"] = wall > 0.0 ? res.sim_time / wall : 0.0;
  j["noise"] = {{"seed", sc.noise.seed},
                {"joint_torque", sc.noise.joint_torque},
                {"joint_velocity", sc.noise.joint_velocity},
                {"imu_gyro", sc.noise.imu_gyro},
                {"imu_acc", sc.noise.imu_acc},
                {"imu_orientation", sc.noise.imu_orientation}};

  if (!opt.out_dir.empty()) {
    const std::filesystem::path out(opt.out_dir);
    write_files_atomic({{out / "identification.csv", csv_text(csv_header(), rows)}, {out / "metrics.json", j.dump(2) + "\n"}});
  }
  return res;
}

}  // namespace pinnpc::experiments
