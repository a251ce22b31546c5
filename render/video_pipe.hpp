// VideoPipe: frames piped to ffmpeg (raw RGB in, H.264 yuv420p MP4 out) when ffmpeg exists.
#pragma once
#include <cstdio>
#include <string>

#include "render/frame_writer.hpp"

namespace propice {

struct ToolCheck {
  bool available = false;
  std::string message;  // what was found, or how to get it
};

// Looks for ffmpeg on PATH and for its libx264 encoder; the message says how to install it.
ToolCheck checkFfmpeg();

class VideoPipe {
 public:
  VideoPipe() = default;
  ~VideoPipe();
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;

  // Starts ffmpeg writing `path` (.mp4) for frames of width x height at `fps`.
  // Throws std::runtime_error (with the install hint) when ffmpeg is missing.
  void open(const std::string& path, int width, int height, double fps, int crf = 20);
  // Sends one frame (must have the opened size). Throws when ffmpeg has gone away.
  void write(const Image& frame);
  // Finishes the file; throws when ffmpeg reported an error. Called by the destructor
  // (which swallows errors).
  void close();
  bool isOpen() const { return pipe_ != nullptr; }
  long framesWritten() const { return frames_; }

 private:
  std::FILE* pipe_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  long frames_ = 0;
  std::string path_;
};

}  // namespace propice
