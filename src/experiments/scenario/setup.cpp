#include "experiments/scenario/setup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/rotation.hpp"
#include "control/robot_scale.hpp"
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
  s.imu_gyro_bias = n.imu_gyro_bias;
  s.imu_acc_bias = n.imu_acc_bias;
  s.imu_gyro_bias_walk = n.imu_gyro_bias_walk;
  s.imu_acc_bias_walk = n.imu_acc_bias_walk;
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
  s.ground_friction = t.friction;
  s.mismatch = sc.mismatch;
  s.actuators = sc.actuators;
  s.payload_motion = sc.payload.motion;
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

}  // namespace pinnpc::experiments
