// H.264 MP4 files from raw RGB frames, through Debian's `ffmpeg` program: the frames are
// piped into its standard input, it encodes on its own threads. The file is written under a
// temporary name (<path>.part) and renamed when ffmpeg has finished it without an error, so a
// reader never takes half a video for a whole one.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>

namespace spmtwin::io {

// Where the encoder looks for ffmpeg: $SPMTWIN_FFMPEG when set, else `ffmpeg` on PATH.
// Returns the program's path; throws std::runtime_error saying what is missing (the program,
// or its libx264 encoder) and how to install it. The answer is computed once per process.
std::string RequireVideoEncoder();

struct VideoFormat {
  int width = 640, height = 480;     // pixels, both even (H.264 in yuv420p halves the chroma)
  double fps = 30.0;                 // frames per second of the file
  int crf = 23;                      // x264's constant rate factor: 0 lossless .. 51 worst
  std::string preset = "ultrafast";  // x264's speed: ultrafast .. veryslow (ffmpeg -preset)
};

class Mp4Encoder {
 public:
  // Starts ffmpeg writing `path` (.part until Finish). Throws std::runtime_error for a format
  // it cannot serve, or when the program cannot start.
  Mp4Encoder(std::string path, const VideoFormat& format);
  // Unfinished: the encoder is stopped and the partial file removed. Never throws.
  ~Mp4Encoder();
  Mp4Encoder(const Mp4Encoder&) = delete;
  Mp4Encoder& operator=(const Mp4Encoder&) = delete;

  // One frame of width x height RGB pixels, rows top-down. Throws OutputError when ffmpeg
  // stopped taking frames (its own message included).
  void Write(const std::uint8_t* rgb);
  // Closes the stream, waits for ffmpeg and renames the file into place. Throws OutputError
  // when ffmpeg failed (its message) or the rename did.
  void Finish();

  const std::string& path() const { return path_; }
  long frames() const { return frames_; }
  // The CPU time ffmpeg used (user and system, s), once it has ended.
  double cpu_seconds() const { return cpu_s_; }

 private:
  [[noreturn]] void FailWithLog(const std::string& what);
  void Stop();
  int Wait();  // waits for ffmpeg; its wait status

  std::string path_, part_path_, log_path_;
  VideoFormat format_;
  pid_t pid_ = -1;
  int pipe_fd_ = -1;
  long frames_ = 0;
  double cpu_s_ = 0.0;
  bool finished_ = false;
};

}  // namespace spmtwin::io
