#pragma once
// A robot's calibration of the kinematic-inertial Kalman filter (docs/estimator.md), as its
// robot map holds it (section `estimator:` of `<stem>.robot.yaml`, sim/robot_map.hpp) and
// RobotDescription carries it. Each field that is set replaces the filter's code default
// (locomotion::KinematicInertialSettings, the field of the same name) for that robot; an unset
// field keeps the code default. Resolution order of the filter's settings in a run: code
// defaults → the robot map's calibration → the scenario (which picks `estimator: kf |
// ground_truth`). Kirin's map has no section: its filter is the code defaults.
#include <array>
#include <optional>

namespace pinnpc {

struct EstimatorCalibration {
  std::optional<double> foot_stiffness;                // N/m, the loaded foot's normal stiffness (δ = F_n / k)
  std::optional<double> foot_compression_offset;       // m, a loaded foot's compression at zero force (δ = δ₀ + F_n / k)
  std::optional<double> rolling_compression_fraction;  // [0, 1], rolling contact point at foot_radius − fraction · δ
  std::optional<double> process_position;              // m/√s, random walk of the base position beyond ∫ v
  std::optional<double> process_velocity;              // m/s/√s, random walk of the base velocity
  std::optional<double> process_foot_stance;           // m/√s, random walk of a stance foot
  std::optional<double> meas_foot_position;            // m, σ of the kinematic foot position rows
  std::optional<double> meas_foot_velocity;            // m/s, σ of a stance leg's velocity rows
  std::optional<double> meas_foot_height;              // m, σ of a stance foot's height row (0: no height rows)
  std::optional<double> trust_ramp_time;               // s, a touching-down foot's contact trust ramp
  std::optional<double> foot_creep_rate;               // m/(s·N), a stance foot's slide per N of horizontal ground force
  std::optional<double> process_attitude;              // rad/√s, the attitude filter's random walk between IMU samples
  std::optional<double> meas_attitude;                 // rad, σ of the IMU's orientation per sample (0: no attitude filter)

  // True when no field is set (the robot runs the code defaults).
  bool empty() const;
  bool operator==(const EstimatorCalibration& other) const = default;
};

// One key of the section: its name (the map key and the KinematicInertialSettings field), the
// member, and the range a map value must lie in (inclusive).
struct EstimatorCalibrationField {
  const char* name;
  std::optional<double> EstimatorCalibration::*member;
  double lo, hi;
};

// The section's keys, in the order a saved map writes them.
inline constexpr std::array<EstimatorCalibrationField, 13> kEstimatorCalibrationFields = {{
    {"foot_stiffness", &EstimatorCalibration::foot_stiffness, 1e2, 1e10},
    {"foot_compression_offset", &EstimatorCalibration::foot_compression_offset, 0.0, 0.1},
    {"rolling_compression_fraction", &EstimatorCalibration::rolling_compression_fraction, 0.0, 1.0},
    {"process_position", &EstimatorCalibration::process_position, 1e-6, 1.0},
    {"process_velocity", &EstimatorCalibration::process_velocity, 1e-6, 10.0},
    {"process_foot_stance", &EstimatorCalibration::process_foot_stance, 1e-6, 1.0},
    {"meas_foot_position", &EstimatorCalibration::meas_foot_position, 1e-6, 1.0},
    {"meas_foot_velocity", &EstimatorCalibration::meas_foot_velocity, 1e-6, 10.0},
    {"meas_foot_height", &EstimatorCalibration::meas_foot_height, 0.0, 1.0},
    {"trust_ramp_time", &EstimatorCalibration::trust_ramp_time, 0.0, 0.5},
    {"foot_creep_rate", &EstimatorCalibration::foot_creep_rate, -0.01, 0.01},
    {"process_attitude", &EstimatorCalibration::process_attitude, 1e-6, 1.0},
    {"meas_attitude", &EstimatorCalibration::meas_attitude, 0.0, 0.1},
}};

inline bool EstimatorCalibration::empty() const {
  for (const auto& f : kEstimatorCalibrationFields)
    if ((this->*f.member).has_value()) return false;
  return true;
}

}  // namespace pinnpc
