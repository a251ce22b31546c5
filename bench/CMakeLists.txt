# bench/: throughput measurements (not tests). render_bench needs render/.
if(TARGET propice_render)
  propice_add_osmesa_executable(render_bench ${CMAKE_CURRENT_SOURCE_DIR}/render_bench.cpp)
endif()
