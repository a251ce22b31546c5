# core/: the simulation library. No VTK, no GL: only Eigen, OpenMP, toml++, nlohmann-json.
# One static library per subsystem folder; each links only the subsystems below it, so an
# include against the arrows of docs/architecture.md fails to link (and tests/architecture
# checks the include lines themselves). propice_core is all of them, for app/, render/, tests/.
function(propice_core_subsystem name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  set(target propice_core_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_compile_options(${target} PRIVATE ${PROPICE_WARNINGS})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)  # headers only
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope} ${CMAKE_SOURCE_DIR})
  foreach(dependency IN LISTS ARGN)
    target_link_libraries(${target} ${scope} ${dependency})
  endforeach()
endfunction()

propice_core_subsystem(base Eigen3::Eigen OpenMP::OpenMP_CXX Threads::Threads hwy::hwy)
target_compile_definitions(propice_core_base PUBLIC PROPICE_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
propice_core_subsystem(scene propice_core_base PkgConfig::TOMLPP)
propice_core_subsystem(ice propice_core_scene)
propice_core_subsystem(bodies propice_core_scene)
propice_core_subsystem(model propice_core_ice propice_core_bodies)
propice_core_subsystem(physics propice_core_model)
propice_core_subsystem(run propice_core_physics nlohmann_json::nlohmann_json)
propice_core_subsystem(analysis propice_core_run)
# The build a checkpoint was written by (core/run/checkpoint.cpp): another one is refused.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE PROPICE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/run/checkpoint.cpp APPEND PROPERTY
             COMPILE_DEFINITIONS PROPICE_VERSION="${PROJECT_VERSION}+${PROPICE_GIT_COMMIT}")

add_library(propice_core INTERFACE)
target_link_libraries(propice_core INTERFACE propice_core_analysis)

# The vector bond passes (core/physics/pmb_*_vector.cpp) are Highway sources compiled for every
# target of the architecture in one file each (foreach_target.h), no -march needed. SSSE3 is
# left out: every x86-64 CPU that has it but not SSE4 is older than 2008. On Arm, Highway's
# fixed-width SVE_256 and SVE2_128 are left out: the passes dispatch to SVE and SVE2
# (pmb_vector_passes.hpp), which run at every vector length, so those two would be compiled
# for nothing.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  target_compile_definitions(propice_core_base PUBLIC
                             "HWY_DISABLED_TARGETS=(HWY_SVE_256|HWY_SVE2_128)")
else()
  target_compile_definitions(propice_core_base PUBLIC HWY_DISABLED_TARGETS=HWY_SSSE3)
endif()
