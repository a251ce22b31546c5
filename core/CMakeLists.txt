# core/: the simulation library. No VTK, no GL: only Eigen, OpenMP, toml++, nlohmann-json.
file(GLOB PROPICE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(propice_core STATIC ${PROPICE_CORE_SOURCES})
target_include_directories(propice_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(propice_core PRIVATE ${PROPICE_WARNINGS})
target_compile_definitions(propice_core PUBLIC PROPICE_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(propice_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP
                                          nlohmann_json::nlohmann_json Threads::Threads)
# The row and stencil passes (core/pmb_row_pass.hpp, core/pmb_stencil_pass.hpp): AVX-512
# versions beside the generic ones on x86-64, chosen at run time.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(propice_core PRIVATE PROPICE_X86_ROW_PASSES)
  # GCC 12's avx512fintrin.h trips its own -Wuninitialized in the reduce and cast
  # intrinsics (GCC bug 105593, fixed in 13); the warning is about the header, not us.
  set_source_files_properties(
    pmb_row_pass_avx512.cpp pmb_stencil_pass_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-march=x86-64-v4;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized;-Wno-maybe-uninitialized>")
endif()
