#pragma once
// Datagen's draws (docs/data.md; the streams of datagen.hpp's header comment): each attempt's
// payload, commands, pushes and speed changes from seeded streams of (seed, index, attempt).
#include <cstdint>
#include <vector>

#include "experiments/datagen/config.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "pinn/dataset.hpp"

namespace pinnpc::experiments {

// One attempt's draw.
struct InstanceDraw {
  std::int64_t index = 0, attempt = 0;
  std::int64_t seed = 0;          // the attempt's seed (from config seed, index, attempt), 63 bits
  PayloadConfig payload;          // truth (mass, CoM offset; default box inertia)
  double yaw0 = 0.0, speed = 0.0, height = 0.0, pitch = 0.0;
  // New speed commands at times after the trot start (excitation.speed_interval), from the
  // stream (seed, index, attempt, "sped"): the other draws do not depend on them.
  std::vector<locomotion::SpeedChange> speed_changes;
  std::vector<pinn::PushRecord> pushes;  // times relative to the record start
  // The gait (index into DatagenConfig::gaits), uniform from the stream (seed, index, "gait")
  // when the config has several — the instance's, kept by its replacement attempts as its
  // payload is (0 otherwise: one-gait configurations draw what they did).
  int gait = 0;
};
InstanceDraw draw_instance(const DatagenConfig& config, std::int64_t index, std::int64_t attempt);
// The seed of the attempt's force dither (its own stream (seed, index, attempt, "dith")).
std::uint64_t dither_seed(const DatagenConfig& config, std::int64_t index, std::int64_t attempt);

}  // namespace pinnpc::experiments
