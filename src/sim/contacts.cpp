#include "sim/simulator_impl.hpp"

#include <algorithm>

namespace pinnpc::sim {

int Simulator::Impl::foot_of_contact(const mjContact& c, bool& foot_is_geom1) const {
  for (int l = 0; l < kNumLegs; ++l) {
    if (c.geom1 == foot_geom[l] && c.geom2 == floor_geom) {
      foot_is_geom1 = true;
      return l;
    }
    if (c.geom2 == foot_geom[l] && c.geom1 == floor_geom) {
      foot_is_geom1 = false;
      return l;
    }
  }
  return -1;
}


// Contact forces of the ground on each foot from the constraint solve in d (world, N).
void Simulator::Impl::collect_contact_forces() {
  for (auto& f : F_contact_W) f.setZero();
  Fn_contact.fill(0.0);
  for (int i = 0; i < d->ncon; ++i) {
    bool foot_first = false;
    const int l = foot_of_contact(d->contact[i], foot_first);
    if (l < 0) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    // frame rows: normal (from geom1 to geom2), tangents; the force acts on geom2 along +.
    const mjtNum* fr = d->contact[i].frame;
    const Vec3 f_W = f6[0] * Vec3(fr) + f6[1] * Vec3(fr + 3) + f6[2] * Vec3(fr + 6);
    F_contact_W[l] += foot_first ? Vec3(-f_W) : f_W;
    Fn_contact[l] += f6[0];
  }
}


double Simulator::max_foot_penetration() const {
  const Impl& s = *impl_;
  double depth = 0.0;
  for (int i = 0; i < s.d->ncon; ++i) {
    bool foot_first = false;
    if (s.foot_of_contact(s.d->contact[i], foot_first) >= 0) depth = std::max(depth, -s.d->contact[i].dist);
  }
  return depth;
}

std::array<FootContactTruth, kNumLegs> Simulator::foot_contacts() const {
  const Impl& s = *impl_;
  std::array<FootContactTruth, kNumLegs> out{};
  for (int i = 0; i < s.d->ncon; ++i) {
    bool foot_first = false;
    const int l = s.foot_of_contact(s.d->contact[i], foot_first);
    if (l < 0) continue;
    out[l].touching = true;
    out[l].penetration_m = std::max(out[l].penetration_m, -s.d->contact[i].dist);
  }
  for (int l = 0; l < kNumLegs; ++l) out[l].normal_force_N = std::max(s.Fn_contact[l], 0.0);
  return out;
}

bool Simulator::torso_contact() const {
  const Impl& s = *impl_;
  for (int i = 0; i < s.d->ncon; ++i) {
    const mjContact& c = s.d->contact[i];
    const int other = c.geom1 == s.floor_geom ? c.geom2 : c.geom2 == s.floor_geom ? c.geom1 : -1;
    if (other >= 0 && s.m->geom_bodyid[other] == s.torso_body) return true;
  }
  return false;
}

}  // namespace pinnpc::sim
