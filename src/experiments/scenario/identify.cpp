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

sim::PayloadSpec payload_spec(const PayloadConfig& p) {
  sim::PayloadSpec s;
  s.mass_kg = p.mass_kg;
  s.com_offset_B = p.com_offset_B;
  if (p.box_size) s.inertia = sim::solid_box_inertia(p.mass_kg, *p.box_size);
  return s;
}

sim::SensorNoise sensor_noise(const NoiseConfig& n) {
  sim::SensorNoise s;
  s.seed = static_cast<unsigned long long>(static_cast<unsigned int>(n.seed));
  s.joint_torque = n.joint_torque;
  s.joint_velocity = n.joint_velocity;
  s.imu_gyro = n.imu_gyro;
  s.imu_acc = n.imu_acc;
  s.imu_orientation = n.imu_orientation;
  return s;
}

sim::SimSettings sim_settings(const Scenario& sc) {
  sim::SimSettings s;
  const TerrainConfig& t = sc.terrain;
  s.terrain.type = t.type == "rough"   ? sim::TerrainSpec::Type::rough
                   : t.type == "slope" ? sim::TerrainSpec::Type::slope
                                       : sim::TerrainSpec::Type::flat;
  s.terrain.height_m = t.height;
  s.terrain.seed = static_cast<unsigned long long>(static_cast<unsigned int>(t.seed));
  s.terrain.angle_rad = t.angle;
  s.terrain.heading_rad = sc.reference.yaw;
  s.terrain.half_extent_m = std::clamp(4.0 + std::abs(sc.reference.speed) * sc.duration, 6.0, 50.0);
  return s;
}

void prepare_simulator(const Scenario& sc, sim::Simulator& simulator) {
  simulator.reset_standing(sc.reference.yaw);
  simulator.set_payload(payload_spec(sc.payload));
  simulator.set_sensor_noise(sensor_noise(sc.noise));
  std::vector<sim::PushEvent> pushes;
  for (const auto& p : sc.pushes) pushes.push_back({p.time, p.duration, p.force_W});
  std::vector<sim::PayloadEvent> loads;
  for (const auto& p : sc.payload_events) loads.push_back({p.time, payload_spec(p.payload)});
  simulator.set_events(std::move(pushes), std::move(loads));
}

control::OpiStandSettings identification_settings(const IdentificationConfig& id, double gait_period, double offset_z,
                                                  const RobotDescription& robot) {
  control::OpiStandSettings s;
  s.ident.max_time = id.max_time;
  s.ident.e_threshold = id.e_threshold;
  s.ident.continuous = id.continuous;
  // The continuous estimate's mass window is one gait period (docs/ident.md); gait period ∈
  // [0.1, 2] s is within the window's range.
  s.ident.trot_mass.window = gait_period;
  s.ident.offset_z = offset_z;
  control::fit_to_robot(s, control::RobotScale::of(robot));
  return s;
}

control::OpiStandSettings identification_settings(const Scenario& sc, const RobotDescription& robot) {
  return identification_settings(sc.identification, sc.gait.period, 0.0, robot);
}

nlohmann::json identification_metrics(const sim::PayloadSpec& truth, const control::ControllerTelemetry& tel) {
  nlohmann::json id;
  const double err = tel.mass_est_kg - truth.mass_kg;
  id["mass_true_kg"] = truth.mass_kg;
  id["mass_est_kg"] = tel.mass_est_kg;
  id["mass_error_kg"] = err;
  id["mass_error_rel"] = truth.mass_kg > 0.0 ? nlohmann::json(std::abs(err) / truth.mass_kg) : nlohmann::json(nullptr);
  id["offset_true_m"] = to_json(truth.com_offset_B);
  id["offset_est_m"] = to_json(tel.offset_est_m);
  id["offset_error_xy_m"] = (tel.offset_est_m - truth.com_offset_B).head<2>().norm();
  id["converged_s"] =
      tel.identification_settled_s >= 0.0 ? nlohmann::json(tel.identification_settled_s) : nlohmann::json(nullptr);
  id["done"] = tel.identification_done;
  id["change_detected_s"] =
      tel.identification_change_s >= 0.0 ? nlohmann::json(tel.identification_change_s) : nlohmann::json(nullptr);
  return id;
}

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
