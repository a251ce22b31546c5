// GlfwWindow: the only place that knows GLFW and the window's GL context. Opens a window with a
// 3.2 core context, runs Dear ImGui's GLFW + OpenGL3 back-ends, turns input into plain events
// for the viewer, and is the RenderContext that SceneView draws into.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "render/frame_writer.hpp"
#include "render/render_context.hpp"

struct GLFWwindow;

namespace propice::gui {

// Input the viewer acts on. Events that Dear ImGui wants (typing into a field, dragging a
// slider, the mouse over a panel) never become InputEvents.
struct InputEvent {
  enum class Kind { Key, Drag, Scroll };
  Kind kind = Kind::Key;
  // Key: lower-case letter, ' ' for space, 27 for Escape; shift held.
  char key = 0;
  bool shift = false;
  // Drag: cursor motion [px, y down] with `button` held (0 left, 1 right, 2 middle).
  int button = 0;
  double dx = 0, dy = 0;
  // Scroll: wheel steps, > 0 away from the user.
  double scroll = 0;
};

// Pixel rectangle in GL convention: origin at the bottom-left of the framebuffer.
struct GlRect {
  int x = 0, y = 0, width = 0, height = 0;
};

class GlfwWindow final : public RenderContext {
 public:
  // Throws std::runtime_error (naming GLFW's reason) when no window can be opened. A size
  // larger than the primary monitor's work area is shrunk to it (fittedToScreen()): a window
  // wider than the screen hides the right-hand panels, the colour bar and the chart's legend.
  GlfwWindow(int width, int height, const std::string& title);
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // RenderContext: the 3D view's part of the framebuffer (see setSceneViewport). VTK leaves
  // its frame in its own framebuffer and the viewer blits it there, because VTK's
  // "blit to current" always targets the window's origin: hence presentsToScreen() false.
  void makeCurrent() override;
  int width() const override { return scene_.width; }
  int height() const override { return scene_.height; }
  void resize(int width, int height) override;
  bool presentsToScreen() const override { return false; }

  void setSceneViewport(const GlRect& rect) { scene_ = rect; }
  const GlRect& sceneViewport() const { return scene_; }
  int framebufferWidth() const;
  int framebufferHeight() const;

  // Whether the requested size was shrunk to the screen, and the size asked for.
  bool fittedToScreen() const {
    return requestedWidth_ != windowWidth_ || requestedHeight_ != windowHeight_;
  }
  int requestedWidth() const { return requestedWidth_; }
  int requestedHeight() const { return requestedHeight_; }

  bool shouldClose() const;
  void requestClose();
  void setTitle(const std::string& title);
  // Seconds since the window opened.
  double time() const;

  // One frame: pollEvents(), beginUi(), build the UI with ImGui:: calls and draw the scene,
  // endUi(), optionally readPixels(), swapBuffers().
  void pollEvents();
  std::vector<InputEvent> takeEvents();
  void beginUi();
  void endUi();
  // Fills `rect` of the back buffer with the background colour (when no scene is drawn).
  void clear(const GlRect& rect);
  // Binds the window's framebuffer for drawing (before blitting the scene into it).
  void bindScreen();
  // The back buffer (call before swapBuffers), rows from the top; `rect` or the whole window.
  Image readPixels() const;
  Image readPixels(const GlRect& rect) const;
  void swapBuffers();

  // Keyboard and mouse callbacks (public for GLFW's C callbacks only).
  void onKey(int key, int action, int mods);
  void onMouseButton(int button, int action);
  void onCursor(double x, double y);
  void onScroll(double dy);

 private:
  GLFWwindow* window_ = nullptr;
  GlRect scene_;
  std::vector<InputEvent> events_;
  int heldButton_ = -1;  // button of the drag in progress, -1: none
  double cursorX_ = 0, cursorY_ = 0;
  bool cursorKnown_ = false;
  int requestedWidth_ = 0, requestedHeight_ = 0;
  int windowWidth_ = 0, windowHeight_ = 0;
};

}  // namespace propice::gui
