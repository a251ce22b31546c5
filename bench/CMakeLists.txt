# bench/: throughput measurements (not tests). render_bench needs render/.
if(TARGET propice_render)
  propice_add_osmesa_executable(render_bench ${CMAKE_CURRENT_SOURCE_DIR}/render_bench.cpp)
endif()

# TEMPORARY (perf engineer's build): the LAMMPS cross-check until tests/CMakeLists.txt adds
# add_subdirectory(validation/lammps).
if(NOT TARGET lammps_crosscheck)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/validation/lammps
                   ${CMAKE_BINARY_DIR}/tests/validation/lammps)
endif()
