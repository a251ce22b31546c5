# tests/render/: off-screen frames of synthetic snapshots (OSMesa, no display), golden images.
if(TARGET propice_render)
  find_package(GTest REQUIRED)
  propice_add_osmesa_executable(propice_render_tests
    ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_view.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_series_video.cpp)
  target_link_libraries(propice_render_tests PRIVATE GTest::gtest_main)
  target_compile_definitions(propice_render_tests PRIVATE
    PROPICE_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  include(GoogleTest)
  # One process per test is not needed: the OSMesa context is per test, VTK state is not shared.
  gtest_discover_tests(propice_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
endif()
