# propice: peridynamic ice milled by a rigid panel propeller.
cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK config finds its MPI target through FindMPI.
project(propice VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PROPICE_NATIVE "Compile for this CPU (-march=native); off gives a portable binary" OFF)
option(PROPICE_BUILD_RENDER "Build render/ and the executables that need VTK" ON)
option(PROPICE_BUILD_GUI "Build propice-gui (GLFW + Dear ImGui)" ON)
option(PROPICE_TSAN "Build with ThreadSanitizer (for the hand-off tests)" OFF)
option(PROPICE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PROPICE_FUZZ "Build the libFuzzer target tests/fuzz (clang; ASan and UBSan everywhere)" OFF)

set(PROPICE_WARNINGS -Wall -Wextra -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict false positives inside libstdc++ for "literal" + std::string
  # at -O2/-O3 (GCC bug 105329); the warning stays on for other compilers.
  list(APPEND PROPICE_WARNINGS -Wno-restrict)
endif()
if(PROPICE_NATIVE)
  add_compile_options(-march=native)
endif()
if(PROPICE_TSAN)
  add_compile_options(-fsanitize=thread -g)
  add_link_options(-fsanitize=thread)
endif()
if(PROPICE_SANITIZE)
  if(PROPICE_TSAN)
    message(FATAL_ERROR "PROPICE_SANITIZE and PROPICE_TSAN cannot be combined; use two build dirs")
  endif()
  # Any undefined behaviour ends the test that met it (no recovery), like a memory error.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PROPICE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PROPICE_FUZZ needs clang (libFuzzer): CXX=clang++-14 cmake ...")
  endif()
  if(PROPICE_TSAN)
    message(FATAL_ERROR "PROPICE_FUZZ and PROPICE_TSAN cannot be combined; use two build dirs")
  endif()
  # Coverage feedback for libFuzzer in every library the target calls, and the sanitizers
  # that turn a memory error or undefined behaviour into a crash the fuzzer reports.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Google Highway: one source for the vector bond passes, compiled for every instruction set
# of the architecture and chosen at run time (core/base/simd_target.hpp).
find_package(hwy REQUIRED)

enable_testing()

add_subdirectory(core)
if(PROPICE_BUILD_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(app)
add_subdirectory(tests)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
