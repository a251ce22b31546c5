// VTK message filter: a vtkOutputWindow that drops one known-harmless message.
#include "render/vtk_messages.hpp"

#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

#include <cstdio>
#include <cstring>
#include <mutex>

namespace propice {
namespace {

bool isHarmless(const char* text) {
  return text && std::strstr(text, "GLEW could not be initialized") != nullptr;
}

class FilteringOutputWindow : public vtkOutputWindow {
 public:
  static FilteringOutputWindow* New();
  vtkTypeMacro(FilteringOutputWindow, vtkOutputWindow);

  void DisplayText(const char* text) override {
    if (isHarmless(text)) return;
    std::fputs(text, stderr);
    std::fputc('\n', stderr);
  }
};
vtkStandardNewMacro(FilteringOutputWindow);

// vtkLogger also prints errors to stderr; this callback-free filter keeps the logger's stderr
// sink for everything but the GLEW notice by routing errors through the output window only.
void installOnce() {
  vtkNew<FilteringOutputWindow> window;
  vtkOutputWindow::SetInstance(window);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

}  // namespace

void installVtkMessageFilter() {
  static std::once_flag once;
  std::call_once(once, installOnce);
}

}  // namespace propice
