# tests/cli/: the built `propice` binary driven as a user would, from the shell.
if(NOT TARGET propice)
  return()
endif()
set(PROPICE_CLI_TEST_OUT ${CMAKE_BINARY_DIR}/tests/cli/out)
add_test(NAME cli.readme_commands
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/readme_commands_test.sh $<TARGET_FILE:propice>
                 ${CMAKE_SOURCE_DIR} ${PROPICE_CLI_TEST_OUT}/readme)
add_test(NAME cli.memory_refusal
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/memory_refusal_test.sh $<TARGET_FILE:propice>
                 ${CMAKE_SOURCE_DIR} ${PROPICE_CLI_TEST_OUT}/memory)
set_tests_properties(cli.readme_commands cli.memory_refusal PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME cli.kill_resume
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/kill_resume_test.sh $<TARGET_FILE:propice>
                 ${CMAKE_CURRENT_LIST_DIR}/mini_milling.toml ${PROPICE_CLI_TEST_OUT}/kill 5 1 rows)
# The same at two stepping threads (OpenMP), three trials, on the lattice stencil (the one-thread
# test walks the partner-list rows): the force loops split the particles in fixed blocks and
# sum each particle's bonds in one thread, so the sums do not depend on timing
# (docs/reliability.md).
add_test(NAME cli.kill_resume_2threads
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/kill_resume_test.sh $<TARGET_FILE:propice>
                 ${CMAKE_CURRENT_LIST_DIR}/mini_milling.toml ${PROPICE_CLI_TEST_OUT}/kill2 3 2 stencil)
set_tests_properties(cli.kill_resume cli.kill_resume_2threads PROPERTIES LABELS cli TIMEOUT 600)
