# Unit and property tests of core/ (one binary, run through ctest).
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB PROPICE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(propice_tests ${PROPICE_TEST_SOURCES})
target_compile_options(propice_tests PRIVATE ${PROPICE_WARNINGS})
target_link_libraries(propice_tests PRIVATE propice_core GTest::gtest_main)
target_compile_definitions(propice_tests PRIVATE PROPICE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(propice_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
                     TEST_FILTER "-TeamFit.AWorkerStepsWithFewerThreadsWhileOthersKeepTheCoresBusy")
# That test keeps every core busy for five seconds on purpose: alone, so that the tests beside
# it under `ctest -j` do not run on a machine it has loaded.
add_test(NAME TeamFit.AWorkerStepsWithFewerThreadsWhileOthersKeepTheCoresBusy
         COMMAND propice_tests --gtest_filter=TeamFit.AWorkerStepsWithFewerThreadsWhileOthersKeepTheCoresBusy)
set_tests_properties(TeamFit.AWorkerStepsWithFewerThreadsWhileOthersKeepTheCoresBusy
                     PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)

if(TARGET propice_render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()

if(TARGET propice-gui AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/lammps/CMakeLists.txt)
  add_subdirectory(validation/lammps)
endif()

if(PROPICE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The subsystem arrows of docs/architecture.md, checked on the include lines.
add_test(NAME architecture.includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)

# The propice binary's command lines, as README.md writes them.
add_subdirectory(cli)
