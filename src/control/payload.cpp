#include "control/payload.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace pinnpc::control {

void validate_payload(double mass_kg, const Vec3& com_offset_B) {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
    std::ostringstream v;
    v << mass_kg;
    throw InputError("", "payload.mass", "expected a finite mass ≥ 0 kg, got " + v.str());
  }
  if (!com_offset_B.allFinite())
    throw InputError("", "payload.com_offset", "expected a finite offset in m, got a non-finite one");
}

Vec3 payload_com_shift(double robot_mass, const Vec3& robot_com_B, double m_p, const Vec3& r_p_B) noexcept {
  Vec3 shift = Vec3::Zero();
  if (m_p > 0.0) shift.head<2>() = m_p * (r_p_B - robot_com_B).head<2>() / (robot_mass + m_p);
  return shift;
}

mpc::HorizonData::PayloadBody payload_body(dynamics::PayloadModel model, const Vec3& box_m, double m_p,
                                           const Vec3& r_p_B) noexcept {
  mpc::HorizonData::PayloadBody b;
  b.composite = model == dynamics::PayloadModel::composite;
  if (!b.composite || !(m_p > 0.0)) return b;
  b.mass_kg = m_p;
  b.com_B = r_p_B;
  b.inertia_B = m_p * dynamics::box_inertia_per_kg(box_m);
  return b;
}

}  // namespace pinnpc::control
