# app/gui/: propice-gui, the interactive viewer (GLFW + Dear ImGui + VTK). Built only with
# PROPICE_BUILD_GUI, render/ and the GLFW and Dear ImGui packages (libglfw3-dev, libimgui-dev).
# It links propice_render but never propice_render_osmesa: OSMesa's GL symbols would shadow GLX's.
if(NOT PROPICE_BUILD_GUI OR NOT TARGET propice_render)
  return()
endif()
find_package(OpenGL COMPONENTS OpenGL)
pkg_check_modules(PROPICE_GLFW IMPORTED_TARGET glfw3)
pkg_check_modules(PROPICE_IMGUI IMPORTED_TARGET imgui)
find_path(PROPICE_IMGUI_BACKENDS imgui_impl_glfw.h PATHS ${PROPICE_IMGUI_INCLUDE_DIRS}
          PATH_SUFFIXES backends)
if(NOT OpenGL_OpenGL_FOUND OR NOT PROPICE_GLFW_FOUND OR NOT PROPICE_IMGUI_FOUND
   OR NOT PROPICE_IMGUI_BACKENDS)
  message(STATUS "propice-gui not built: needs libglfw3-dev and libimgui-dev "
                 "(apt-get install libglfw3-dev libimgui-dev)")
  return()
endif()

add_executable(propice-gui
  ${CMAKE_CURRENT_LIST_DIR}/main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/figure_format.cpp
  ${CMAKE_CURRENT_LIST_DIR}/glfw_window.cpp
  ${CMAKE_CURRENT_LIST_DIR}/imgui_widgets.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_parameters.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_session.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_3d_view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_checkpoint.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_input.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_loads_panel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_output.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_panel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_parameters_panel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_run_controls.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_scenes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_status.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_teaching_panel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/viewer_view_panel.cpp)
target_compile_options(propice-gui PRIVATE ${PROPICE_WARNINGS})
# Third-party headers as system headers: -Werror applies to our code only.
target_include_directories(propice-gui SYSTEM PRIVATE ${PROPICE_IMGUI_INCLUDE_DIRS}
                                                      ${PROPICE_IMGUI_BACKENDS})
# Debian's libimgui.a holds the GLFW and OpenGL3 back-ends; its GL loader needs libdl.
target_link_libraries(propice-gui PRIVATE propice_render propice_core CLI11::CLI11
                                          PkgConfig::PROPICE_IMGUI PkgConfig::PROPICE_GLFW
                                          OpenGL::GL ${CMAKE_DL_LIBS})
set_target_properties(propice-gui PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app)
