#pragma once
// RobotMeasurement's per-foot arrays hold Eigen fixed-size types, whose default constructor
// leaves them uninitialized; tests start from an all-zero measurement.
#include "common/robot_measurement.hpp"

namespace pinnpc::locomotion::test {

inline RobotMeasurement zero_measurement() {
  RobotMeasurement m;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.p_WF[leg].setZero();
    m.v_WF[leg].setZero();
    m.J_F[leg].setZero();
    m.F_contact_W[leg].setZero();
  }
  m.contact.fill(false);
  return m;
}

}  // namespace pinnpc::locomotion::test
