// RenderContext: the one thing render/ needs from a GL context (OSMesa off-screen buffer for
// the batch tool, a GLFW window for the GUI): make it current and tell its size.
#pragma once

namespace propice {

class RenderContext {
 public:
  virtual ~RenderContext() = default;
  // Makes the context current on the calling thread.
  virtual void makeCurrent() = 0;
  // Drawable size in pixels.
  virtual int width() const = 0;
  virtual int height() const = 0;
  // Resizes the drawable when the context owns it (off-screen); a window may ignore it.
  virtual void resize(int width, int height) = 0;
  // True when VTK must blit its frame into the context's current framebuffer (a window);
  // false when frames are only read back (off-screen).
  virtual bool presentsToScreen() const = 0;
};

}  // namespace propice
