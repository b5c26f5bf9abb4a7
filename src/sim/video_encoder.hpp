#pragma once
// H.264 encoding of raw RGB frames into an MP4 file through the `ffmpeg` binary (Debian's
// ffmpeg package, found on PATH; scripts/install-deps.sh installs it). No MuJoCo here: the
// encoder takes pixels, sim::VideoRecorder (video_recorder.hpp) renders them.
//
// The file appears atomically (the project's rule for files a user keeps): ffmpeg writes a
// temporary sibling of the target (temp_sibling, common/file_util.hpp), which finish()
// renames onto the target once ffmpeg has exited with status 0. An encoder destroyed
// without finish() (an error, a fall through an exception) removes the temporary file.
//
// ffmpeg runs as a child process (posix_spawnp, no shell) reading the frames on its stdin:
//   ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -an -c:v libx264 -pix_fmt yuv420p
//          -preset veryfast -crf CRF -movflags +faststart -f mp4 TMP
// Its stderr (errors only: -loglevel error) goes to an anonymous temporary file whose last
// line ends the exception message when it fails.
#include <filesystem>
#include <string>
#include <sys/types.h>

#include "common/interrupt.hpp"

namespace pinnpc::sim {

struct EncoderSettings {
  int width = 640;    // pixels, even (yuv420p), in [16, 4096]
  int height = 360;   // pixels, even, in [16, 4096]
  double fps = 30.0;  // frames per second of the video, in (0, 1000]
  int crf = 28;       // x264 constant rate factor, in [0, 51] (lower: better, larger)
  // Throws InputError("", "video.<field>", "expected …, got …").
  void validate() const;
};

class VideoEncoder {
 public:
  // Validates the settings, creates the target's missing parent directories and starts
  // ffmpeg writing to a temporary sibling of `path`. Throws std::runtime_error
  // "video: cannot run ffmpeg (…)" if the binary is missing or cannot start (the
  // directories it created are removed again), "video: …: cannot create directory" else.
  VideoEncoder(const std::filesystem::path& path, const EncoderSettings& settings);
  ~VideoEncoder();  // if not finished: closes ffmpeg's input, waits for it, removes the temporary
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Writes one frame: width × height × 3 bytes, RGB, top row first. Blocks while ffmpeg is
  // behind (the pipe is full). Throws std::runtime_error "video: ffmpeg stopped (…)" if ffmpeg
  // exited. SIGPIPE is blocked in the calling thread during the write (no process-wide change).
  void write(const unsigned char* rgb);
  // Closes ffmpeg's input, waits for it to finish the file and renames the temporary onto the
  // target. Throws std::runtime_error "video: ffmpeg failed (…)" on a non-zero exit status.
  void finish();

  long frames() const { return frames_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void start();
  int wait_child();  // ffmpeg's exit status (−1 if it did not exit normally)
  std::string ffmpeg_error() const;  // the last line ffmpeg wrote to its stderr
  void abandon() noexcept;

  std::filesystem::path path_, tmp_;
  TempPathGuard tmp_guard_{tmp_};  // removed by an interrupt (common/interrupt.hpp)
  EncoderSettings settings_;
  pid_t child_ = -1;
  int in_fd_ = -1;        // write end of ffmpeg's stdin
  int err_fd_ = -1;       // ffmpeg's stderr (an anonymous temporary file)
  long frames_ = 0;
  bool finished_ = false;
};

}  // namespace pinnpc::sim
