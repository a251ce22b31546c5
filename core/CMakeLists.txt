# core/: the simulation library. No VTK, no GL: only Eigen, OpenMP, toml++, nlohmann-json.
file(GLOB PROPICE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(propice_core STATIC ${PROPICE_CORE_SOURCES})
target_include_directories(propice_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(propice_core PRIVATE ${PROPICE_WARNINGS})
target_compile_definitions(propice_core PUBLIC PROPICE_ASSET_DIR="${CMAKE_SOURCE_DIR}/assets")
target_link_libraries(propice_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP
                                          nlohmann_json::nlohmann_json Threads::Threads)
