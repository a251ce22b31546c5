# bench/: throughput measurements (not tests). render_bench needs render/.
if(TARGET propice_render)
  propice_add_osmesa_executable(render_bench ${CMAKE_CURRENT_SOURCE_DIR}/render_bench.cpp)
endif()

# stencil_library_bench: the stencil pass in Highway (core/) and in xsimd, timed on the same
# inputs (docs/performance.md, "Highway or xsimd"). xsimd chooses the instruction set at
# compile time, so its pass is compiled once per set with that set's flags (the -m flags of
# Highway's targets: AVX2 with FMA; AVX-512 F, VL, DQ, BW). Built only where xsimd is
# installed (Debian: libxsimd-dev) and on x86-64, the sets it is written for. Its headers
# only: Debian's xsimd target also links `xtl`, a library the package does not bring.
find_package(xsimd QUIET)
if(xsimd_FOUND AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(simd_libraries ${CMAKE_CURRENT_SOURCE_DIR}/simd_libraries)
  set(xsimd_passes)
  foreach(set IN ITEMS 1 2 3)
    if(set EQUAL 1)
      set(flags -msse4.2)
    elseif(set EQUAL 2)
      set(flags -mavx2 -mfma)
    else()
      set(flags -mavx512f -mavx512vl -mavx512dq -mavx512bw -mfma)
      # GCC 12 warns that the _mm512_undefined_* inside its own AVX-512 intrinsics are used
      # uninitialized once they are inlined into code built with -mavx512f (GCC bug 105593,
      # fixed in 13); Highway's sources, built with target attributes instead, do not trigger it.
      if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
        list(APPEND flags -Wno-uninitialized -Wno-maybe-uninitialized)
      endif()
    endif()
    add_library(stencil_pass_xsimd_${set} OBJECT ${simd_libraries}/stencil_pass_xsimd.cpp)
    target_compile_definitions(stencil_pass_xsimd_${set} PRIVATE PROPICE_XSIMD_SET=${set})
    target_compile_options(stencil_pass_xsimd_${set} PRIVATE ${PROPICE_WARNINGS} ${flags})
    target_link_libraries(stencil_pass_xsimd_${set} PRIVATE propice_core_physics)
    target_include_directories(stencil_pass_xsimd_${set} SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
    list(APPEND xsimd_passes $<TARGET_OBJECTS:stencil_pass_xsimd_${set}>)
  endforeach()
  add_executable(stencil_library_bench ${simd_libraries}/stencil_library_bench.cpp
                                       ${xsimd_passes})
  target_compile_options(stencil_library_bench PRIVATE ${PROPICE_WARNINGS})
  target_link_libraries(stencil_library_bench PRIVATE propice_core_physics)
  target_include_directories(stencil_library_bench SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
endif()
