# The libFuzzer target over the scene reader, the propeller geometry reader and the `--set`
# parser (fuzz_inputs.cpp), with its seed corpus made from assets/ (seed_corpus.cmake).
# Built only with -DPROPICE_FUZZ=ON and clang; run with tests/fuzz/run_fuzz.sh.
add_executable(propice_fuzz_inputs fuzz_inputs.cpp input_parts.cpp heap_peak.cpp)
target_compile_options(propice_fuzz_inputs PRIVATE ${PROPICE_WARNINGS} -fsanitize=fuzzer)
target_link_options(propice_fuzz_inputs PRIVATE -fsanitize=fuzzer)
# Only what the target calls (readers, estimate, model): CI builds no more than it needs.
target_link_libraries(propice_fuzz_inputs PRIVATE propice_core_run)

set(PROPICE_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seed_corpus)
file(GLOB seed_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/scenes/*.toml
     ${CMAKE_SOURCE_DIR}/assets/propellers/*.toml)
add_custom_command(
  OUTPUT ${PROPICE_FUZZ_SEEDS}.stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT_DIR=${PROPICE_FUZZ_SEEDS}
          -DDICT=${CMAKE_CURRENT_BINARY_DIR}/fuzz_inputs.dict -P
          ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${PROPICE_FUZZ_SEEDS}.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.cmake ${seed_sources}
          ${CMAKE_SOURCE_DIR}/docs/scene-format.md ${CMAKE_SOURCE_DIR}/docs/propeller-format.md
  COMMENT "Writing the fuzz seed corpus")
add_custom_target(propice_fuzz_seeds ALL DEPENDS ${PROPICE_FUZZ_SEEDS}.stamp)
add_dependencies(propice_fuzz_inputs propice_fuzz_seeds)
