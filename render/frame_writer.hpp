// Frames: read back what a view rendered, write PNGs atomically (temp name + rename), compare
// images (golden tests).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkRenderWindow;

namespace propice {

// 8-bit RGB image, rows from the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3

  const std::uint8_t* pixel(int x, int y) const {
    return &rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(x))];
  }
};

// Writes PNGs for a render window; keeps its VTK pipeline between frames.
class FrameWriter {
 public:
  // compressionLevel 0..9 (zlib): 1 saves ~6 ms per 1280x720 frame against zlib's default 6,
  // for files ~25 % larger (docs/rendering.md). Rows are not filtered (see encodePng).
  explicit FrameWriter(int compressionLevel = 1);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Reads back the last rendered frame of `window` (call after SceneView::render).
  Image capture(vtkRenderWindow* window);
  // capture() and write `path` (written as path + ".tmp", then renamed). Throws on I/O errors.
  Image write(vtkRenderWindow* window, const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNG I/O for images outside a render window. Throw std::runtime_error on failure.
void writePng(const Image& image, const std::string& path, int compressionLevel = 1);
Image readPng(const std::string& path);

struct ImageDifference {
  std::size_t differingPixels = 0;  // pixels with any channel differing by > tolerance
  double differingFraction = 0;     // differingPixels / pixel count (1 for size mismatch)
  int maxChannelDifference = 0;
};
ImageDifference compareImages(const Image& a, const Image& b, int tolerance);

}  // namespace propice
