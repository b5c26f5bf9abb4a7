#include "sim/video_recorder.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "common/stopwatch.hpp"
#include "sim/mujoco_view.hpp"

namespace pinnpc::sim {

namespace {

// Rendering choices (docs/outputs.md, "Video"). Mesa's llvmpipe renders on the CPU: no
// multisampling (it would quadruple the fill cost) and a 1024² shadow map (MuJoCo's default
// 4096² costs more than the rest of the frame).
constexpr int kShadowMapSize = 1024;
constexpr int kMaxSceneGeoms = 2000;
constexpr std::array<float, 4> kPayloadRgba = {0.10f, 0.35f, 0.90f, 1.0f};
constexpr double kPointPayloadHalfSize = 0.05;  // m, half-size of the cube drawn for a zero inertia
// The floor grid (the model's floor is a uniform plane: without lines a tracking camera shows
// no motion): lines every kGridSpacing m over ±kGridHalfExtent m around the robot.
constexpr double kGridSpacing = 0.5;         // m
constexpr double kGridHalfExtent = 6.0;      // m
constexpr double kGridLineHalfWidth = 0.006;  // m
constexpr std::array<float, 4> kGridRgba = {0.45f, 0.45f, 0.45f, 1.0f};

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: {
      char b[16];
      std::snprintf(b, sizeof b, "0x%04x", static_cast<unsigned>(e));
      return b;
    }
  }
}

[[noreturn]] void egl_fail(const std::string& what) {
  throw std::runtime_error("video: EGL: " + what + " failed (" + egl_error_name(eglGetError()) +
                           "; headless rendering needs Mesa's EGL, libegl-mesa0)");
}

// A desktop-OpenGL context on Mesa's surfaceless EGL platform, without any surface (MuJoCo
// renders into its own offscreen framebuffer object).
struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;

  EglContext() {
    const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext || !std::strstr(ext, "EGL_MESA_platform_surfaceless"))
      throw std::runtime_error(std::string("video: EGL: Mesa's surfaceless platform (EGL_MESA_platform_surfaceless) is ") +
                               (ext ? "not available" : "not available, nor any EGL implementation") +
                               ": headless rendering needs Mesa's EGL (libegl-mesa0)");
    display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) egl_fail("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) egl_fail("eglInitialize on the surfaceless platform");
    const EGLint attributes[] = {EGL_RED_SIZE,     8, EGL_GREEN_SIZE,   8, EGL_BLUE_SIZE,       8,
                                 EGL_DEPTH_SIZE,  24, EGL_STENCIL_SIZE, 8, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                 EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display, attributes, &config, 1, &n)) egl_fail("eglChooseConfig");
    if (n < 1) throw std::runtime_error("video: EGL: no RGB8 / depth 24 / stencil 8 OpenGL configuration");
    if (!eglBindAPI(EGL_OPENGL_API)) egl_fail("eglBindAPI(EGL_OPENGL_API)");
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) egl_fail("eglCreateContext");
    make_current();
  }
  ~EglContext() {
    if (context != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    // No eglTerminate: the display is the process's one surfaceless display, which other
    // recorders may be using.
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  bool try_make_current() const noexcept {
    return eglGetCurrentContext() == context || eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  }
  void make_current() const {
    if (!try_make_current()) egl_fail("eglMakeCurrent (surfaceless)");
  }
};

// While alive, a MuJoCo error (mju_error, which by default prints and exits the process)
// throws std::runtime_error instead.
[[noreturn]] void throw_mujoco_error(const char* msg) {
  throw std::runtime_error(std::string("video: MuJoCo renderer: ") + msg);
}

class MujocoErrorsThrow {
 public:
  MujocoErrorsThrow() : previous_(mju_user_error) { mju_user_error = throw_mujoco_error; }
  ~MujocoErrorsThrow() { mju_user_error = previous_; }
  MujocoErrorsThrow(const MujocoErrorsThrow&) = delete;
  MujocoErrorsThrow& operator=(const MujocoErrorsThrow&) = delete;

 private:
  void (*previous_)(const char*);
};

}  // namespace

void VideoSettings::validate() const {
  encoder.validate();
  require_setting(std::isfinite(distance_m) && distance_m > 0.0 && distance_m <= 100.0, "", "video.distance",
                  "a distance in (0, 100] m", distance_m);
  require_setting(std::isfinite(elevation_deg) && std::abs(elevation_deg) <= 89.0, "", "video.elevation",
                  "an elevation in [-89, 89] deg", elevation_deg);
  require_setting(std::isfinite(azimuth_offset_deg), "", "video.azimuth_offset", "a finite angle (deg)",
                  azimuth_offset_deg);
}

struct VideoRecorder::Impl {
  MujocoView view;
  VideoSettings settings;
  double t0 = 0.0, dt = 0.0;  // s, time of frame 0 and the simulator's step
  long next_frame = 0;        // index of the next due frame

  std::unique_ptr<EglContext> egl;
  mjvScene scene;
  mjrContext context;
  mjvCamera camera;
  mjvOption option;
  bool scene_made = false, context_made = false;
  std::unique_ptr<VideoEncoder> encoder;

  std::vector<unsigned char> bottom_up, frame;  // RGB, as read back / top row first
  VideoStats stats;

  Impl(const Simulator& sim, const VideoSettings& s) : view(mujoco_view(sim)), settings(s) {
    mjv_defaultScene(&scene);
    mjr_defaultContext(&context);
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&option);
  }

  ~Impl() {
    encoder.reset();  // without finish(): no file
    if (context_made && egl->try_make_current()) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
  }

  int width() const { return settings.encoder.width; }
  int height() const { return settings.encoder.height; }

  // EGL, then MuJoCo's scene and renderer: the offscreen buffer is sized for the video
  // through a copy of the model (the simulator's model is not touched).
  void make_renderer() {
    egl = std::make_unique<EglContext>();
    const MujocoErrorsThrow errors;
    mjv_makeScene(view.m, &scene, kMaxSceneGeoms);
    scene_made = true;
    mjModel* copy = mj_copyModel(nullptr, view.m);
    copy->vis.global.offwidth = width();
    copy->vis.global.offheight = height();
    copy->vis.quality.offsamples = 0;
    copy->vis.quality.shadowsize = kShadowMapSize;
    try {
      mjr_makeContext(copy, &context, mjFONTSCALE_100);
    } catch (...) {
      mj_deleteModel(copy);
      throw;
    }
    mj_deleteModel(copy);
    context_made = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    if (context.currentBuffer != mjFB_OFFSCREEN || context.offWidth < width() || context.offHeight < height())
      throw std::runtime_error("video: MuJoCo renderer: no offscreen buffer of " + std::to_string(width()) + "x" +
                               std::to_string(height()) + " px");
  }

  void aim_camera() {
    const mjtNum* R = view.d->xmat + 9 * view.torso_body;  // row-major, torso → world
    const double heading_deg = std::atan2(R[3], R[0]) * 180.0 / std::numbers::pi;
    camera.type = mjCAMERA_FREE;
    camera.distance = settings.distance_m;
    camera.elevation = settings.elevation_deg;
    camera.azimuth = heading_deg + settings.azimuth_offset_deg;
  }

  // The payload's inertia box (see the header), appended to the scene as a decor geom.
  void add_payload_geom() {
    const mjModel* m = view.m;
    const mjData* d = view.d;
    const int b = view.payload_body;
    const double mass = m->body_mass[b];
    if (!(mass > 0.0) || scene.ngeom >= scene.maxgeom) return;
    const mjtNum* I = m->body_inertia + 3 * b;  // principal moments, axes = columns of ximat
    mjtNum half[3];
    for (int i = 0; i < 3; ++i)
      half[i] = std::sqrt(std::max(0.0, 1.5 * (I[(i + 1) % 3] + I[(i + 2) % 3] - I[i]) / mass));
    if (std::max({half[0], half[1], half[2]}) < 1e-3) std::fill(half, half + 3, kPointPayloadHalfSize);
    const mjtNum* axes = d->ximat + 9 * b;
    const mjtNum* R_WT = d->xmat + 9 * view.torso_body;
    const mjtNum z_T[3] = {R_WT[2], R_WT[5], R_WT[8]};
    double extent = 0.0;  // the box's half-extent along the torso's z
    for (int i = 0; i < 3; ++i)
      extent += half[i] * std::abs(axes[i] * z_T[0] + axes[3 + i] * z_T[1] + axes[6 + i] * z_T[2]);
    const mjtNum* com = d->xipos + 3 * b;
    const mjtNum* origin = d->xpos + 3 * view.torso_body;
    double height = 0.0;  // the CoM's height above the torso origin, along the torso's z
    for (int a = 0; a < 3; ++a) height += (com[a] - origin[a]) * z_T[a];
    const double top = m->geom_pos[3 * view.torso_geom + 2] + m->geom_size[3 * view.torso_geom + 2];
    const double lift = std::max(0.0, top + extent - height);
    mjtNum pos[3];
    for (int a = 0; a < 3; ++a) pos[a] = com[a] + lift * z_T[a];
    mjvGeom* g = scene.geoms + scene.ngeom++;
    mjv_initGeom(g, mjGEOM_BOX, half, pos, axes, kPayloadRgba.data());
    g->category = mjCAT_DECOR;
  }

  // Floor grid lines (thin flat boxes on the floor plane), aligned with the world axes,
  // around the camera's lookat point.
  void add_floor_grid() {
    const double z = view.d->geom_xpos[3 * view.floor_geom + 2] + 0.001;
    const int n = static_cast<int>(kGridHalfExtent / kGridSpacing);
    const double cx = kGridSpacing * std::round(camera.lookat[0] / kGridSpacing);
    const double cy = kGridSpacing * std::round(camera.lookat[1] / kGridSpacing);
    const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int axis = 0; axis < 2; ++axis)
      for (int i = -n; i <= n && scene.ngeom < scene.maxgeom; ++i) {
        const double offset = i * kGridSpacing;
        const mjtNum pos[3] = {axis == 0 ? cx : cx + offset, axis == 0 ? cy + offset : cy, z};
        const mjtNum size[3] = {axis == 0 ? kGridHalfExtent : kGridLineHalfWidth,
                                axis == 0 ? kGridLineHalfWidth : kGridHalfExtent, 0.001};
        mjvGeom* g = scene.geoms + scene.ngeom++;
        mjv_initGeom(g, mjGEOM_BOX, size, pos, identity, kGridRgba.data());
        g->category = mjCAT_DECOR;
      }
  }

  void render() {
    egl->make_current();
    const MujocoErrorsThrow errors;
    for (int a = 0; a < 3; ++a) camera.lookat[a] = view.d->xpos[3 * view.torso_body + a];
    mjv_updateScene(view.m, view.d, &option, nullptr, &camera, mjCAT_ALL, &scene);
    add_floor_grid();
    add_payload_geom();
    const mjrRect viewport = {0, 0, width(), height()};
    mjr_render(viewport, &scene, &context);
    char values[64];
    std::snprintf(values, sizeof values, "%.2f s\n%.1f kg", view.d->time, view.m->body_mass[view.payload_body]);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "time\npayload", values, &context);
    mjr_readPixels(bottom_up.data(), nullptr, viewport, &context);
    const std::size_t row = static_cast<std::size_t>(width()) * 3;
    for (int r = 0; r < height(); ++r)
      std::memcpy(frame.data() + static_cast<std::size_t>(r) * row,
                  bottom_up.data() + static_cast<std::size_t>(height() - 1 - r) * row, row);
  }
};

VideoRecorder::VideoRecorder(const Simulator& sim, const std::filesystem::path& path, const VideoSettings& settings)
    : impl_(std::make_unique<Impl>(sim, settings)) {
  settings.validate();
  if (path.extension() != ".mp4")
    throw InputError("", "video", "expected a file name ending in .mp4, got '" + path.string() + "'");
  Impl& s = *impl_;
  s.t0 = sim.time();
  s.dt = sim.timestep();
  const std::size_t bytes = static_cast<std::size_t>(s.width()) * static_cast<std::size_t>(s.height()) * 3;
  s.bottom_up.assign(bytes, 0);
  s.frame.assign(bytes, 0);
  s.make_renderer();
  s.aim_camera();
  s.encoder = std::make_unique<VideoEncoder>(path, settings.encoder);
}

VideoRecorder::~VideoRecorder() = default;

bool VideoRecorder::record_if_due() {
  Impl& s = *impl_;
  const double t_due = s.t0 + static_cast<double>(s.next_frame) / s.settings.encoder.fps;
  if (s.view.d->time < t_due - 0.5 * s.dt) return false;
  const auto t0 = std::chrono::steady_clock::now();
  s.render();
  s.stats.render_ms.push_back(ms_since(t0));
  const auto t1 = std::chrono::steady_clock::now();
  s.encoder->write(s.frame.data());
  s.stats.write_ms.push_back(ms_since(t1));
  ++s.next_frame;
  return true;
}

void VideoRecorder::finish() {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->encoder->finish();
  impl_->stats.finish_ms = ms_since(t0);
}

long VideoRecorder::frames() const { return impl_->encoder->frames(); }
const VideoStats& VideoRecorder::stats() const { return impl_->stats; }
const std::vector<unsigned char>& VideoRecorder::last_frame() const { return impl_->frame; }

}  // namespace pinnpc::sim
