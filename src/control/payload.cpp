#include "control/payload.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace pinnpc::control {

void validate_payload(const dynamics::PayloadEstimate& payload) {
  const double mass_kg = payload.mass_kg;
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
    std::ostringstream v;
    v << mass_kg;
    throw InputError("", "payload.mass", "expected a finite mass ≥ 0 kg, got " + v.str());
  }
  if (!payload.p_BP_B.allFinite())
    throw InputError("", "payload.com_offset", "expected a finite offset in m, got a non-finite one");
}

Vec3 payload_com_shift(double robot_mass, const Vec3& robot_com_B, const dynamics::PayloadEstimate& payload) noexcept {
  Vec3 shift = Vec3::Zero();
  const double m_p = payload.mass_kg;
  if (m_p > 0.0) shift.head<2>() = m_p * payload.p_CP_B(robot_com_B).head<2>() / (robot_mass + m_p);
  return shift;
}

mpc::HorizonData::PayloadBody payload_body(dynamics::PayloadModel model, const Vec3& box_m,
                                           const dynamics::PayloadEstimate& payload) noexcept {
  const double m_p = payload.mass_kg;
  mpc::HorizonData::PayloadBody b;
  b.composite = model == dynamics::PayloadModel::composite;
  if (!b.composite || !(m_p > 0.0)) return b;
  b.mass_kg = m_p;
  b.com_B = payload.p_BP_B;
  b.inertia_B = m_p * dynamics::box_inertia_per_kg(box_m);
  return b;
}

}  // namespace pinnpc::control
