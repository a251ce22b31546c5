// glXGetProcAddress for executables that render through OSMesa with Debian's X-only VTK.
// VTK loads GL entry points through GLEW's GLX path; exporting these two symbols from the
// executable (ENABLE_EXPORTS) hands GLEW OSMesa's entry points instead of GLX's.
#include <GL/osmesa.h>

using PropiceGlProc = void (*)();

extern "C" {

__attribute__((visibility("default"))) PropiceGlProc glXGetProcAddressARB(
    const unsigned char* name) {
  return reinterpret_cast<PropiceGlProc>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

__attribute__((visibility("default"))) PropiceGlProc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}

}  // extern "C"
