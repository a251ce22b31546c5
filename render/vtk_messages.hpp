// VTK message filter: drops VTK's harmless "GLEW could not be initialized" notice (logged once
// per window when VTK renders into an OSMesa or GLFW context it did not create), forwards the rest.
#pragma once

namespace propice {

// Installs the filter as VTK's output window; idempotent and thread-safe.
void installVtkMessageFilter();

}  // namespace propice
