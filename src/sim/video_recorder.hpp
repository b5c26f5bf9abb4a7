#pragma once
// Offscreen video of a Simulator: MuJoCo's renderer in a headless EGL context (Mesa's
// surfaceless platform: no display, no GPU needed), frames encoded to H.264 MP4 by
// sim::VideoEncoder (ffmpeg). This header does not include MuJoCo or EGL (pimpl).
//
// What a frame shows (docs/outputs.md, "Video"):
//   - the model's geoms (robot, floor) at the simulator's last position evaluation — in the
//     loop protocol (simulator.hpp) the state at t after measure();
//   - the payload, which has no geom in the model: a blue solid box with the payload's mass
//     and inertia (the box whose principal moments they are), drawn in the renderer's scene
//     only (the model and its dynamics are untouched), at the payload's CoM and principal
//     axes, lifted along the torso's z axis until it rests on the torso's top face when the
//     CoM lies lower (the usual case: offsets are in the torso's plane); none when the mass is 0;
//   - an overlay, top left: simulated time and the payload's mass.
// Camera: a free camera whose lookat point is the torso origin at every frame, at
// `distance_m`, `elevation_deg`, and an azimuth fixed at the robot's heading at the first
// frame + `azimuth_offset_deg` (the view turns with neither the gait's yaw wobble nor later
// turns).
//
// Frames are due at t0 + n / fps of simulated time (t0: the simulator's time when the
// recorder is made, n = 0, 1, …): record_if_due() at each tick records frame n at the first
// tick with t ≥ t0 + n / fps − dt / 2. A run of duration D at 1 kHz from t0 = 0 gives
// floor((D − dt / 2) · fps) + 1 frames, i.e. a video of D s (±1 frame).
//
// One recorder per thread at a time is the tested use (an EGL context is current per
// thread; the recorder makes its own current again before each frame). MuJoCo errors during
// rendering (mju_error) are turned into std::runtime_error for the duration of the call.
#include <filesystem>
#include <memory>
#include <vector>

#include "sim/simulator.hpp"
#include "sim/video_encoder.hpp"

namespace pinnpc::sim {

struct VideoSettings {
  EncoderSettings encoder;             // size (640 × 360 px), 30 fps, CRF 28
  double distance_m = 2.2;             // m, camera–lookat distance, in (0, 100]
  double elevation_deg = -25.0;        // deg, camera elevation (negative: looking down), in [-89, 89]
  double azimuth_offset_deg = 120.0;   // deg, camera azimuth − the robot's initial heading
                                       // (90: seen from its right side; 120: right and front)
  // Throws InputError("", "video.<field>", "expected …, got …").
  void validate() const;
};

// Wall-clock cost of the video, one entry per frame (milliseconds).
struct VideoStats {
  std::vector<double> render_ms;  // scene update + OpenGL render + read-back + flip
  std::vector<double> write_ms;   // handing the frame to ffmpeg (blocks while ffmpeg is behind)
  double finish_ms = 0.0;         // finish(): ffmpeg flushing the encoder, the +faststart pass, rename
};

class VideoRecorder {
 public:
  // Creates the EGL context, the MuJoCo scene and renderer (offscreen buffer of the video's
  // size) and starts the encoder on `path` (must end in ".mp4"). `sim` must outlive the
  // recorder. Throws InputError("", "video.<field>", …) for bad settings or path and
  // std::runtime_error "video: EGL: … failed (…)" if no headless EGL/OpenGL context can be
  // made, "video: MuJoCo renderer: …" if MuJoCo cannot render in it, or the encoder's error.
  VideoRecorder(const Simulator& sim, const std::filesystem::path& path, const VideoSettings& settings = {});
  ~VideoRecorder();  // without finish(): no file (the encoder removes its temporary)
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  // Records the simulator's current state as the next frame if it is due (see above);
  // returns whether it did. Throws std::runtime_error if rendering or encoding fails.
  bool record_if_due();
  // Ends the video: the file at `path` is complete when this returns. Throws the encoder's
  // errors (then no file).
  void finish();

  long frames() const;
  const VideoStats& stats() const;
  // The last recorded frame, width × height × 3 bytes, RGB, top row first (zeros before the
  // first frame).
  const std::vector<unsigned char>& last_frame() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pinnpc::sim
