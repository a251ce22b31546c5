// VideoPipe: popen("ffmpeg ...") with SIGPIPE blocked around writes, so that a dying ffmpeg
// becomes an error message instead of killing the process.
#include "render/video_pipe.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <stdexcept>

namespace propice {
namespace {

constexpr const char* kInstallHint = "install it with: apt-get install ffmpeg";

std::string findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    // Appends, not operator+: GCC 12 reports a false -Wrestrict on `dir + "/" + name`.
    std::string candidate = dir.empty() ? std::string(".") : dir;
    candidate.append("/").append(name);
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// Writes with SIGPIPE blocked in this thread; a pending SIGPIPE is consumed afterwards.
bool writeAll(std::FILE* f, const void* data, std::size_t bytes) {
  sigset_t pipeSet, old;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &old);
  const bool ok = std::fwrite(data, 1, bytes, f) == bytes && std::fflush(f) == 0;
  if (!ok) {
    const timespec zero{0, 0};
    while (sigtimedwait(&pipeSet, nullptr, &zero) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

ToolCheck checkFfmpeg() {
  const std::string exe = findOnPath("ffmpeg");
  if (exe.empty()) return {false, std::string("ffmpeg is not on PATH; ") + kInstallHint};
  std::FILE* p = ::popen((shellQuote(exe) + " -hide_banner -encoders 2>/dev/null").c_str(), "r");
  bool x264 = false;
  if (p) {
    char line[512];
    while (std::fgets(line, sizeof line, p))
      if (std::string(line).find("libx264") != std::string::npos) x264 = true;
    ::pclose(p);
  }
  if (!x264) {
    return {false, exe + " has no libx264 encoder; " + kInstallHint + " (Debian's build has it)"};
  }
  return {true, exe};
}

VideoPipe::~VideoPipe() {
  try {
    close();
  } catch (...) {
  }
}

void VideoPipe::open(const std::string& path, int width, int height, double fps, int crf) {
  if (pipe_) throw std::runtime_error("VideoPipe: already open for '" + path_ + "'");
  const ToolCheck ffmpeg = checkFfmpeg();
  if (!ffmpeg.available)
    throw std::runtime_error("cannot write video '" + path + "': " + ffmpeg.message);
  if (width <= 0 || height <= 0 || !(fps > 0))
    throw std::invalid_argument("VideoPipe: bad size or fps");
  std::ostringstream cmd;
  // yuv420p needs even sizes: pad by one pixel when odd. -movflags +faststart: playable while
  // streaming. ffmpeg's own messages go to a log beside the video.
  cmd << shellQuote(ffmpeg.message) << " -y -hide_banner -loglevel error"
      << " -f rawvideo -pix_fmt rgb24 -s " << width << "x" << height << " -r " << fps << " -i -"
      << " -vf " << shellQuote("pad=ceil(iw/2)*2:ceil(ih/2)*2")
      << " -c:v libx264 -preset veryfast -crf " << crf << " -pix_fmt yuv420p -movflags +faststart "
      << shellQuote(path) << " 2>" << shellQuote(path + ".ffmpeg.log");
  pipe_ = ::popen(cmd.str().c_str(), "w");
  if (!pipe_) throw std::runtime_error("could not start ffmpeg for '" + path + "'");
  width_ = width;
  height_ = height;
  frames_ = 0;
  path_ = path;
}

void VideoPipe::write(const Image& frame) {
  if (!pipe_) throw std::runtime_error("VideoPipe: not open");
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("VideoPipe: frame is " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + ", video is " +
                                std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (!writeAll(pipe_, frame.rgb.data(), frame.rgb.size())) {
    ::pclose(pipe_);
    pipe_ = nullptr;
    throw std::runtime_error("ffmpeg stopped while writing '" + path_ + "'; see " + path_ +
                             ".ffmpeg.log");
  }
  ++frames_;
}

void VideoPipe::close() {
  if (!pipe_) return;
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) {
    throw std::runtime_error("ffmpeg failed writing '" + path_ + "' (status " +
                             std::to_string(status) + "); see " + path_ + ".ffmpeg.log");
  }
  std::remove((path_ + ".ffmpeg.log").c_str());
}

}  // namespace propice
