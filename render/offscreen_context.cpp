// OffscreenContext: OSMesa context creation per docs/rendering.md ("OSMesa with Debian's VTK").
#include "render/offscreen_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

#include "render/vtk_messages.hpp"

namespace propice {

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  installVtkMessageFilter();
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            2,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl_->context) {
    throw std::runtime_error(
        "OSMesa could not create an OpenGL 3.2 core context (is libosmesa6 installed?)");
  }
  resize(width, height);
}

OffscreenContext::~OffscreenContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void OffscreenContext::resize(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OffscreenContext: size must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  width_ = width;
  height_ = height;
  buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  makeCurrent();
}

void OffscreenContext::makeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " buffer");
  }
}

const char* OffscreenContext::rendererName() {
  using GetString = const unsigned char* (*)(unsigned int);
  auto getString = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  if (!getString) return "unknown";
  const unsigned char* name = getString(0x1F01);  // GL_RENDERER
  return name ? reinterpret_cast<const char*>(name) : "unknown";
}

}  // namespace propice
