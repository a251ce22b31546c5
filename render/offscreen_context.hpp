// OffscreenContext: an OSMesa core-profile GL context drawing into a buffer it owns.
// Link through propice_add_osmesa_executable (render/CMakeLists.txt), never into the GUI.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "render/render_context.hpp"

namespace propice {

class OffscreenContext final : public RenderContext {
 public:
  // Throws std::runtime_error when OSMesa cannot create a 3.2 core context.
  OffscreenContext(int width, int height);
  ~OffscreenContext() override;
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void makeCurrent() override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  void resize(int width, int height) override;
  bool presentsToScreen() const override { return false; }

  // The GL_RENDERER string of the current context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  static const char* rendererName();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> buffer_;  // RGBA, owned for OSMesa's lifetime
};

}  // namespace propice
