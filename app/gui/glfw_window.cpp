// The GLFW window, its GL 3.2 core context and Dear ImGui's GLFW + OpenGL3 back-ends
// (DESIGN.md: "VTK inside a GLFW window with Dear ImGui").
#include "app/gui/glfw_window.hpp"

#define GL_GLEXT_PROTOTYPES  // core 3.2 entry points straight from libOpenGL (GLVND)
#define GLFW_INCLUDE_GLCOREARB
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace propice::gui {

namespace {

std::string& lastGlfwError() {
  static std::string message;
  return message;
}

void onGlfwError(int code, const char* description) {
  lastGlfwError() = "GLFW error " + std::to_string(code) + ": " + description;
}

GlfwWindow& self(GLFWwindow* w) {
  return *static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w));
}

void keyCallback(GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
  self(w).onKey(key, action, mods);
}
void mouseButtonCallback(GLFWwindow* w, int button, int action, int /*mods*/) {
  self(w).onMouseButton(button, action);
}
void cursorCallback(GLFWwindow* w, double x, double y) {
  self(w).onCursor(x, y);
}
void scrollCallback(GLFWwindow* w, double /*dx*/, double dy) {
  self(w).onScroll(dy);
}

// A readable proportional font when the system has one; ImGui's built-in bitmap font otherwise.
void loadFont() {
  ImGuiIO& io = ImGui::GetIO();
  for (const char* path :
       {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"}) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
      if (io.Fonts->AddFontFromFileTTF(path, 15.0f)) return;
    }
  }
  io.Fonts->AddFontDefault();
}

// Restores the framebuffer bindings and viewport that VTK's GL state cache believes in after
// the window draws into the default framebuffer.
class BindingGuard {
 public:
  BindingGuard() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
  }
  ~BindingGuard() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  }
  BindingGuard(const BindingGuard&) = delete;
  BindingGuard& operator=(const BindingGuard&) = delete;

 private:
  GLint draw_ = 0, read_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
};

}  // namespace

GlfwWindow::GlfwWindow(int width, int height, const std::string& title) {
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    throw std::runtime_error("cannot open a window (" + lastGlfwError() +
                             "); propice-gui needs a display: set DISPLAY, or run it under "
                             "xvfb-run");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 2);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  requestedWidth_ = width;
  requestedHeight_ = height;
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
    int x = 0, y = 0, areaWidth = 0, areaHeight = 0;
    glfwGetMonitorWorkarea(monitor, &x, &y, &areaWidth, &areaHeight);
    if (areaWidth > 0) width = std::min(width, areaWidth);
    if (areaHeight > 0) height = std::min(height, areaHeight);
  }
  windowWidth_ = width;
  windowHeight_ = height;
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string reason = lastGlfwError();
    glfwTerminate();
    throw std::runtime_error("cannot create a window with an OpenGL 3.2 core context (" + reason +
                             ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // the viewer paces frames itself; Xvfb has no vertical sync
  glfwSetWindowUserPointer(window_, this);
  // Installed before ImGui's back-end, which chains to them after updating its own state.
  glfwSetKeyCallback(window_, keyCallback);
  glfwSetMouseButtonCallback(window_, mouseButtonCallback);
  glfwSetCursorPosCallback(window_, cursorCallback);
  glfwSetScrollCallback(window_, scrollCallback);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the user's working directory
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0;
  style.FrameRounding = 3;
  style.WindowBorderSize = 0;
  loadFont();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 150");
  scene_ = {0, 0, framebufferWidth(), framebufferHeight()};
}

GlfwWindow::~GlfwWindow() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::makeCurrent() {
  if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
}

void GlfwWindow::resize(int width, int height) {
  glfwSetWindowSize(window_, width, height);
}

int GlfwWindow::framebufferWidth() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int GlfwWindow::framebufferHeight() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

bool GlfwWindow::shouldClose() const {
  return glfwWindowShouldClose(window_) != 0;
}
void GlfwWindow::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void GlfwWindow::setTitle(const std::string& title) {
  glfwSetWindowTitle(window_, title.c_str());
}
double GlfwWindow::time() const {
  return glfwGetTime();
}

void GlfwWindow::pollEvents() {
  glfwPollEvents();
}

std::vector<InputEvent> GlfwWindow::takeEvents() {
  std::vector<InputEvent> out;
  out.swap(events_);
  return out;
}

void GlfwWindow::onKey(int key, int action, int mods) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (ImGui::GetIO().WantTextInput) return;  // typing into a field
  InputEvent e;
  e.kind = InputEvent::Kind::Key;
  e.shift = (mods & GLFW_MOD_SHIFT) != 0;
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) {
    e.key = static_cast<char>('a' + (key - GLFW_KEY_A));
  } else if (key == GLFW_KEY_SPACE) {
    e.key = ' ';
  } else if (key == GLFW_KEY_ESCAPE) {
    e.key = 27;
  } else {
    return;
  }
  events_.push_back(e);
}

void GlfwWindow::onMouseButton(int button, int action) {
  if (action == GLFW_PRESS && heldButton_ < 0) {
    // A press over a panel belongs to ImGui for the whole drag.
    if (ImGui::GetIO().WantCaptureMouse) return;
    if (button == GLFW_MOUSE_BUTTON_LEFT) heldButton_ = 0;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) heldButton_ = 1;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE) heldButton_ = 2;
  } else if (action == GLFW_RELEASE) {
    heldButton_ = -1;
  }
}

void GlfwWindow::onCursor(double x, double y) {
  if (cursorKnown_ && heldButton_ >= 0) {
    InputEvent e;
    e.kind = InputEvent::Kind::Drag;
    e.button = heldButton_;
    e.shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
              glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    e.dx = x - cursorX_;
    e.dy = y - cursorY_;
    events_.push_back(e);
  }
  cursorX_ = x;
  cursorY_ = y;
  cursorKnown_ = true;
}

void GlfwWindow::onScroll(double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  InputEvent e;
  e.kind = InputEvent::Kind::Scroll;
  e.scroll = dy;
  events_.push_back(e);
}

void GlfwWindow::beginUi() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void GlfwWindow::endUi() {
  ImGui::Render();
  BindingGuard guard;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, framebufferWidth(), framebufferHeight());
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void GlfwWindow::bindScreen() {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
}

void GlfwWindow::clear(const GlRect& rect) {
  BindingGuard guard;
  GLfloat color[4];
  glGetFloatv(GL_COLOR_CLEAR_VALUE, color);
  const GLboolean scissor = glIsEnabled(GL_SCISSOR_TEST);
  GLint box[4];
  glGetIntegerv(GL_SCISSOR_BOX, box);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.width, rect.height);
  glClearColor(0.16f, 0.18f, 0.22f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glClearColor(color[0], color[1], color[2], color[3]);
  glScissor(box[0], box[1], box[2], box[3]);
  if (!scissor) glDisable(GL_SCISSOR_TEST);
}

Image GlfwWindow::readPixels() const {
  return readPixels({0, 0, framebufferWidth(), framebufferHeight()});
}

Image GlfwWindow::readPixels(const GlRect& rect) const {
  Image image;
  if (rect.width <= 0 || rect.height <= 0) return image;
  BindingGuard guard;
  GLint alignment = 4;
  glGetIntegerv(GL_PACK_ALIGNMENT, &alignment);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  image.width = rect.width;
  image.height = rect.height;
  const std::size_t row = static_cast<std::size_t>(rect.width) * 3;
  std::vector<std::uint8_t> bottomUp(row * static_cast<std::size_t>(rect.height));
  glReadPixels(rect.x, rect.y, rect.width, rect.height, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
  glPixelStorei(GL_PACK_ALIGNMENT, alignment);
  image.rgb.resize(bottomUp.size());
  for (int y = 0; y < rect.height; ++y) {
    const std::size_t src = static_cast<std::size_t>(rect.height - 1 - y) * row;
    std::copy_n(bottomUp.begin() + static_cast<std::ptrdiff_t>(src), row,
                image.rgb.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row));
  }
  return image;
}

void GlfwWindow::swapBuffers() {
  glfwSwapBuffers(window_);
}

}  // namespace propice::gui
