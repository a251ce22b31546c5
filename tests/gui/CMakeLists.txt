# tests/gui/: propice-gui under Xvfb (screenshot, bad scene, keyboard via xdotool) and a
# ThreadSanitizer build of the worker <-> viewer hand-off. Paths use CMAKE_CURRENT_LIST_DIR.
find_package(GTest)

# --- ThreadSanitizer: the core sources compiled into the test itself, with -fsanitize=thread.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
check_cxx_source_compiles("int main() { return 0; }" PROPICE_HAVE_TSAN)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
# Not in a PROPICE_SANITIZE build: ThreadSanitizer and AddressSanitizer exclude each other.
if(GTest_FOUND AND PROPICE_HAVE_TSAN AND NOT PROPICE_SANITIZE)
  file(GLOB PROPICE_TSAN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*/*.cpp)
  add_executable(propice_handoff_tsan ${CMAKE_CURRENT_LIST_DIR}/test_handoff_tsan.cpp
                                      ${PROPICE_TSAN_CORE_SOURCES})
  target_include_directories(propice_handoff_tsan PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(propice_handoff_tsan PRIVATE
                             PROPICE_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
  target_compile_options(propice_handoff_tsan PRIVATE ${PROPICE_WARNINGS} -fsanitize=thread -g -O1)
  target_link_options(propice_handoff_tsan PRIVATE -fsanitize=thread)
  target_link_libraries(propice_handoff_tsan PRIVATE GTest::gtest_main Eigen3::Eigen
                        OpenMP::OpenMP_CXX PkgConfig::TOMLPP nlohmann_json::nlohmann_json
                        Threads::Threads hwy::hwy)
  target_compile_definitions(propice_handoff_tsan PRIVATE HWY_DISABLED_TARGETS=HWY_SSSE3)
  add_test(NAME gui.handoff_tsan COMMAND propice_handoff_tsan)
  # libgomp is not instrumented: one OpenMP thread keeps its internals out of the report.
  # halt_on_error turns any report into a failure.
  set_tests_properties(gui.handoff_tsan PROPERTIES LABELS "gui;tsan" TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=1;TSAN_OPTIONS=halt_on_error=1 second_deadlock_stack=1")
endif()

# --- propice-gui under Xvfb.
if(NOT TARGET propice-gui)
  return()
endif()
add_executable(gui_screenshot_check ${CMAKE_CURRENT_LIST_DIR}/gui_screenshot_check.cpp)
target_compile_options(gui_screenshot_check PRIVATE ${PROPICE_WARNINGS})
target_link_libraries(gui_screenshot_check PRIVATE propice_render)

find_program(PROPICE_XVFB_RUN xvfb-run)
find_program(PROPICE_XVFB Xvfb)
find_program(PROPICE_XDOTOOL xdotool)
set(PROPICE_GUI_TEST_OUT ${CMAKE_BINARY_DIR}/tests/gui/out)
if(PROPICE_XVFB_RUN)
  add_test(NAME gui.screenshot
           COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/screenshot_test.sh $<TARGET_FILE:propice-gui>
                   $<TARGET_FILE:gui_screenshot_check> ${CMAKE_CURRENT_LIST_DIR}/tiny.toml
                   ${PROPICE_GUI_TEST_OUT})
  add_test(NAME gui.bad_scene
           COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/bad_scene_test.sh $<TARGET_FILE:propice-gui>
                   $<TARGET_FILE:gui_screenshot_check> ${CMAKE_CURRENT_LIST_DIR}/bad.toml
                   ${PROPICE_GUI_TEST_OUT})
  set_tests_properties(gui.screenshot gui.bad_scene PROPERTIES LABELS gui TIMEOUT 120)
else()
  message(STATUS "gui tests under Xvfb skipped: apt-get install xvfb")
endif()
if(PROPICE_XVFB AND PROPICE_XDOTOOL)
  add_test(NAME gui.keyboard
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/keyboard_test.sh $<TARGET_FILE:propice-gui>
                   ${CMAKE_CURRENT_LIST_DIR}/tiny.toml ${PROPICE_GUI_TEST_OUT})
  set_tests_properties(gui.keyboard PROPERTIES LABELS gui TIMEOUT 120)
else()
  message(STATUS "gui keyboard test skipped: apt-get install xvfb xdotool")
endif()
