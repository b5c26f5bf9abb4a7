#pragma once
// Internal to src/sim (the only module that includes MuJoCo): the MuJoCo model and data of a
// Simulator, for the renderer (video_recorder.cpp). Nothing outside src/sim includes this.
#include <mujoco/mujoco.h>

#include "sim/simulator.hpp"

namespace pinnpc::sim {

struct MujocoView {
  const mjModel* m = nullptr;  // the simulator's live model (payload edits change it)
  // The simulator's data. Non-const only because mjv_updateScene takes mjData*: the renderer
  // reads the state (and uses d's stack as scratch), it never writes qpos, qvel or time.
  mjData* d = nullptr;
  int torso_body = -1;
  int torso_geom = -1;
  int floor_geom = -1;
  int payload_body = -1;
};

// The view of `sim`'s model and data; valid while `sim` lives (and is not moved from).
MujocoView mujoco_view(const Simulator& sim);

}  // namespace pinnpc::sim
