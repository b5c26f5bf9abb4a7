// sim::VideoRecorder and sim::VideoEncoder: frames due at n / fps, the file appearing only when
// finished, what a frame shows (robot, payload box, tracking camera), errors. Needs EGL (Mesa)
// and ffmpeg: without them these tests fail, they do not skip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/error.hpp"
#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"
#include "sim/video_recorder.hpp"

using namespace pinnpc;
using pinnpc::sim::PayloadSpec;
using pinnpc::sim::Simulator;
using pinnpc::sim::VideoRecorder;
namespace fs = std::filesystem;

namespace {

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

// A fresh empty directory, removed with the object.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("pinnpc-video-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), {})); }
};

Simulator standing_robot(double payload_kg) {
  Simulator s(kModel);
  s.reset_standing(0.0);
  PayloadSpec p;
  p.mass_kg = payload_kg;
  s.set_payload(p);
  return s;
}

// `ticks` of the stand controller, offering a frame to `video` (if any) at each tick.
void stand_for(Simulator& s, control::StandController& c, int ticks, VideoRecorder* video) {
  Vec12 tau;
  for (int k = 0; k < ticks; ++k) {
    const RobotMeasurement& m = s.measure();
    c.step(m, tau);
    if (video) video->record_if_due();
    s.step(tau);
  }
}

// Pixels of the payload's blue (the torso is brown, legs, floor and grid grey).
struct BluePixels {
  long count = 0;
  double mean_x = 0.0, mean_y = 0.0;  // px, centroid (x right, y down)
};

BluePixels blue_pixels(const std::vector<unsigned char>& rgb, int width) {
  BluePixels b;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int r = rgb[i], g = rgb[i + 1], bl = rgb[i + 2];
    if (bl > 60 && bl > r + 40 && bl > g + 30) {
      const long px = static_cast<long>(i / 3);
      ++b.count;
      b.mean_x += static_cast<double>(px % width);
      b.mean_y += static_cast<double>(px / width);
    }
  }
  if (b.count > 0) b.mean_x /= static_cast<double>(b.count), b.mean_y /= static_cast<double>(b.count);
  return b;
}

double luminance_stddev(const std::vector<unsigned char>& rgb) {
  double sum = 0.0, sq = 0.0;
  const double n = static_cast<double>(rgb.size() / 3);
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const double y = 0.299 * rgb[i] + 0.587 * rgb[i + 1] + 0.114 * rgb[i + 2];
    sum += y;
    sq += y * y;
  }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sq / n - mean * mean));
}

}  // namespace

TEST(VideoRecorder, RecordsAFrameEveryPeriodAndTheFileAppearsOnlyWhenFinished) {
  TempDir dir;
  Simulator s = standing_robot(50.0);
  control::StandController c(s.description());
  c.reset(s.measure());
  const fs::path file = dir.path / "sub" / "run.mp4";  // a missing directory is created
  VideoRecorder video(s, file);
  stand_for(s, c, 1000, &video);  // 1 s at 1 kHz, 30 fps: frames at 0, 1/30, …, 29/30 s
  EXPECT_EQ(video.frames(), 30);
  EXPECT_EQ(video.stats().render_ms.size(), 30u);
  EXPECT_EQ(video.stats().write_ms.size(), 30u);
  EXPECT_FALSE(fs::exists(file));  // ffmpeg writes a temporary sibling until finish()
  ASSERT_EQ(std::distance(fs::directory_iterator(file.parent_path()), {}), 1);
  EXPECT_EQ(fs::directory_iterator(file.parent_path())->path().filename().string().rfind("run.mp4.tmp", 0), 0u);
  video.finish();
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), {}), 1);  // the temporary is gone
  // An MP4: its first box is 'ftyp'.
  std::ifstream f(file, std::ios::binary);
  char head[8] = {};
  f.read(head, 8);
  EXPECT_EQ(std::string(head + 4, 4), "ftyp");
  EXPECT_GT(fs::file_size(file), 1000u);
}

TEST(VideoRecorder, FrameShowsTheRobotWithItsPayloadAndTheCameraFollowsTheBase) {
  TempDir dir;
  Simulator s = standing_robot(50.0);
  VideoRecorder video(s, dir.path / "a.mp4");
  ASSERT_TRUE(video.record_if_due());
  const std::vector<unsigned char>& frame = video.last_frame();
  const int w = 640, h = 360;
  ASSERT_EQ(frame.size(), static_cast<std::size_t>(w * h * 3));
  EXPECT_GT(luminance_stddev(frame), 20.0);  // not a blank or uniform frame
  const BluePixels here = blue_pixels(frame, w);
  EXPECT_GT(here.count, w * h / 100);  // the payload box covers well over 1 % of the frame
  EXPECT_NEAR(here.mean_x, w / 2.0, 0.15 * w);
  EXPECT_NEAR(here.mean_y, h / 2.0, 0.3 * h);

  // The base moved 3 m along x and 2 m along y: at the next frame the camera has followed it.
  VecX qpos = s.qpos();
  qpos(0) += 3.0;
  qpos(1) += 2.0;
  s.set_state(qpos, VecX::Zero(s.qvel().size()));
  do {
    s.step(Vec12::Zero());
    s.measure();
  } while (!video.record_if_due());
  const BluePixels there = blue_pixels(video.last_frame(), w);
  EXPECT_GT(there.count, w * h / 100);
  EXPECT_NEAR(there.mean_x, here.mean_x, 0.05 * w);
  EXPECT_NEAR(there.mean_y, here.mean_y, 0.1 * h);
  video.finish();
}

TEST(VideoRecorder, NoPayloadNoBox) {
  TempDir dir;
  Simulator s = standing_robot(0.0);
  VideoRecorder video(s, dir.path / "none.mp4");
  ASSERT_TRUE(video.record_if_due());
  EXPECT_GT(luminance_stddev(video.last_frame()), 20.0);
  EXPECT_EQ(blue_pixels(video.last_frame(), 640).count, 0);
  video.finish();
}

TEST(VideoRecorder, RecordingDoesNotChangeTheSimulation) {
  TempDir dir;
  Simulator a = standing_robot(50.0), b = standing_robot(50.0);
  control::StandController ca(a.description()), cb(b.description());
  ca.reset(a.measure());
  cb.reset(b.measure());
  VideoRecorder video(a, dir.path / "a.mp4");
  stand_for(a, ca, 500, &video);
  stand_for(b, cb, 500, nullptr);
  EXPECT_EQ(video.frames(), 15);
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.qpos(), b.qpos());  // bit for bit
  EXPECT_EQ(a.qvel(), b.qvel());
  video.finish();
}

TEST(VideoRecorder, DestroyedWithoutFinishLeavesNoFile) {
  TempDir dir;
  Simulator s = standing_robot(50.0);
  {
    VideoRecorder video(s, dir.path / "run.mp4");
    for (int k = 0; k < 100; ++k) {
      video.record_if_due();
      s.step(Vec12::Zero());
      s.measure();
    }
    EXPECT_EQ(video.frames(), 3);
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(VideoRecorder, BadSettingsAndPathsAreInputErrors) {
  TempDir dir;
  Simulator s = standing_robot(0.0);
  const auto field_of = [&](const sim::VideoSettings& v, const fs::path& p) -> std::string {
    try {
      VideoRecorder video(s, p, v);
    } catch (const InputError& e) {
      return e.field();
    }
    return "no error";
  };
  sim::VideoSettings odd;
  odd.encoder.width = 641;
  EXPECT_EQ(field_of(odd, dir.path / "a.mp4"), "video.width");
  sim::VideoSettings fps;
  fps.encoder.fps = 0.0;
  EXPECT_EQ(field_of(fps, dir.path / "a.mp4"), "video.fps");
  sim::VideoSettings crf;
  crf.encoder.crf = 60;
  EXPECT_EQ(field_of(crf, dir.path / "a.mp4"), "video.crf");
  sim::VideoSettings elevation;
  elevation.elevation_deg = 95.0;
  EXPECT_EQ(field_of(elevation, dir.path / "a.mp4"), "video.elevation");
  EXPECT_EQ(field_of({}, dir.path / "a.avi"), "video");
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(VideoEncoder, MissingFfmpegIsAOneLineErrorAndWritesNothing) {
  TempDir dir;
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (dir.path / "no-such-bin").c_str(), 1);
  std::string what;
  try {
    sim::VideoEncoder encoder(dir.path / "out" / "run.mp4", {});
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  setenv("PATH", path.c_str(), 1);
  EXPECT_NE(what.find("video: cannot run ffmpeg (not found on PATH"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_EQ(dir.entries(), 0u);  // the directory it would have written to is not left behind
}

TEST(VideoEncoder, FfmpegStoppingIsAnErrorNotACrash) {
  // The target's directory vanishes after the start: ffmpeg cannot open its output once it has
  // read the first frame and exits; the writes then fail with EPIPE (SIGPIPE, blocked in the
  // writing thread, does not kill the process) and the error carries ffmpeg's message.
  TempDir dir;
  sim::EncoderSettings s;
  sim::VideoEncoder encoder(dir.path / "sub" / "run.mp4", s);
  fs::remove_all(dir.path / "sub");
  const std::vector<unsigned char> frame(static_cast<std::size_t>(s.width * s.height * 3), 128);
  std::string what;
  try {
    for (int k = 0; k < 100; ++k) encoder.write(frame.data());
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("video: ffmpeg stopped ("), std::string::npos) << what;
  EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_LT(encoder.frames(), 100);
}

TEST(VideoEncoder, AFailedRenameRemovesTheTemporary) {
  TempDir dir;
  sim::EncoderSettings s;
  const fs::path target = dir.path / "run.mp4";
  sim::VideoEncoder encoder(target, s);
  const std::vector<unsigned char> frame(static_cast<std::size_t>(s.width * s.height * 3), 128);
  encoder.write(frame.data());
  fs::create_directories(target / "x");  // a non-empty directory where the file should go
  std::string what;
  try {
    encoder.finish();
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("video: " + target.string() + ": cannot write"), std::string::npos) << what;
  EXPECT_EQ(dir.entries(), 1u);  // the blocking directory only: the temporary was removed
}
