#include "experiments/datagen/draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "common/random.hpp"

namespace pinnpc::experiments {

namespace {

constexpr std::uint32_t kPayloadStream = 0x7061796cU;  // "payl"
constexpr std::uint32_t kCommandStream = 0x636d6473U;  // "cmds"
constexpr std::uint32_t kDitherStream = 0x64697468U;   // "dith"
constexpr std::uint32_t kSpeedStream = 0x73706564U;    // "sped"
constexpr std::uint32_t kGaitStream = 0x67616974U;     // "gait"

std::mt19937_64 stream(std::int64_t seed, std::int64_t index, std::int64_t attempt, std::uint32_t tag) {
  const auto s = static_cast<std::uint64_t>(seed);
  std::seed_seq seq{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32),
                    static_cast<std::uint32_t>(attempt), tag};
  std::array<std::uint32_t, 2> w{};
  seq.generate(w.begin(), w.end());
  return std::mt19937_64((static_cast<std::uint64_t>(w[0]) << 32) | w[1]);
}

}  // namespace

InstanceDraw draw_instance(const DatagenConfig& c, std::int64_t index, std::int64_t attempt) {
  InstanceDraw d;
  d.index = index;
  d.attempt = attempt;
  std::mt19937_64 pay = stream(c.seed, index, 0, kPayloadStream);
  d.payload.mass_kg = c.payload.mass_kg.at(uniform01(pay));
  d.payload.com_offset_B.x() = c.payload.com_offset_xy_m.at(uniform01(pay));
  d.payload.com_offset_B.y() = c.payload.com_offset_xy_m.at(uniform01(pay));
  d.payload.com_offset_B.z() = c.payload.com_offset_z_m;

  std::mt19937_64 cmd = stream(c.seed, index, attempt, kCommandStream);
  d.seed = static_cast<std::int64_t>(cmd() >> 1);
  const ExcitationConfig& e = c.excitation;
  d.yaw0 = e.yaw_rad.at(uniform01(cmd));
  d.speed = e.speed_mps.at(uniform01(cmd));
  d.height = e.height_m.at(uniform01(cmd));
  d.pitch = e.pitch_rad.at(uniform01(cmd));
  const double slot = (c.duration - 2.0 * e.push_margin_s) / std::max(1, e.pushes);
  for (int k = 0; k < e.pushes; ++k) {
    pinn::PushRecord p;
    p.duration_s = e.push_duration_s.at(uniform01(cmd));
    const double latest = std::max(0.0, slot - p.duration_s);
    p.time_s = e.push_margin_s + k * slot + latest * uniform01(cmd);
    const double angle = 2.0 * M_PI * uniform01(cmd);
    const double f = e.push_force_N.at(uniform01(cmd));
    p.force_W = Vec3(f * std::cos(angle), f * std::sin(angle), 0.0);
    d.pushes.push_back(p);
  }
  if (e.speed_interval_s.hi > 0.0) {
    std::mt19937_64 sp = stream(c.seed, index, attempt, kSpeedStream);
    for (double t = e.speed_interval_s.at(uniform01(sp)); t < c.duration; t += e.speed_interval_s.at(uniform01(sp)))
      d.speed_changes.push_back({t, e.speed_mps.at(uniform01(sp))});
  }
  if (c.gaits.size() > 1) {
    std::mt19937_64 g = stream(c.seed, index, 0, kGaitStream);  // kept by a replacement attempt, as the payload
    d.gait = std::min(static_cast<int>(uniform01(g) * static_cast<double>(c.gaits.size())),
                      static_cast<int>(c.gaits.size()) - 1);
  }
  return d;
}

std::uint64_t dither_seed(const DatagenConfig& c, std::int64_t index, std::int64_t attempt) {
  return stream(c.seed, index, attempt, kDitherStream)();
}

}  // namespace pinnpc::experiments
