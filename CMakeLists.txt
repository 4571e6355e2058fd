cmake_minimum_required(VERSION 3.22)
project(corridor VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(CORRIDOR_WERROR "Treat compiler warnings as errors" ON)
option(CORRIDOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORRIDOR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CORRIDOR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CORRIDOR_WITH_MPI "Build MPI support for multi-process campaigns" OFF)
option(CORRIDOR_FUZZ "Build the readers' random-mutation fuzzer (scripts/fuzz, not a test)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CorridorDependencies)
include(CorridorTargets)

# ---------------------------------------------------------------------------
# Libraries: one target per folder (core is split by component; corridor_core
# gathers them). Dependencies point one way: cli -> montecarlo/reports ->
# core/dispersions.
# ---------------------------------------------------------------------------
configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/corridor/version.h @ONLY)

corridor_add_library(corridor_common core/common
  PUBLIC_DEPS Eigen3::Eigen fmt::fmt yaml-cpp)
target_include_directories(corridor_common PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
corridor_add_library(corridor_models core/models PUBLIC_DEPS corridor_common)
corridor_add_library(corridor_plant core/plant
  PUBLIC_DEPS corridor_models PRIVATE_DEPS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared)
corridor_add_library(corridor_mission core/mission PUBLIC_DEPS corridor_models corridor_plant)
corridor_add_library(corridor_solver core/solver
  PUBLIC_DEPS corridor_common PRIVATE_DEPS Corridor::SuiteSparse)
corridor_add_library(corridor_h5 core/h5 PUBLIC_DEPS corridor_common PRIVATE_DEPS Corridor::HDF5)
corridor_add_library(corridor_io core/io PUBLIC_DEPS corridor_plant corridor_h5)
corridor_add_library(corridor_scp core/scp PUBLIC_DEPS corridor_mission corridor_solver
  PRIVATE_DEPS TBB::tbb)
# The plug-in interface headers (include/corridor), installed with the
# package as Corridor::guidance_plugin (docs/plugins.md).
add_library(corridor_guidance_plugin INTERFACE)
add_library(Corridor::guidance_plugin ALIAS corridor_guidance_plugin)
set_target_properties(corridor_guidance_plugin PROPERTIES EXPORT_NAME guidance_plugin)
target_include_directories(corridor_guidance_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(corridor_guidance_plugin INTERFACE cxx_std_17)
corridor_add_library(corridor_guidance core/guidance
  PUBLIC_DEPS corridor_scp
  PRIVATE_DEPS corridor_guidance_plugin nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# A mission file with the typed settings of its optimizer and guidance blocks
# (setup::MissionFile), one layer above core/scp and core/guidance.
corridor_add_library(corridor_setup core/setup PUBLIC_DEPS corridor_guidance)

add_library(corridor_core INTERFACE)
target_link_libraries(corridor_core INTERFACE
  corridor_common corridor_models corridor_plant corridor_mission corridor_solver corridor_h5
  corridor_scp corridor_guidance corridor_setup corridor_io)

corridor_add_library(corridor_dispersions dispersions PUBLIC_DEPS corridor_common Corridor::BoostMath)
corridor_add_library(corridor_montecarlo montecarlo
  PUBLIC_DEPS corridor_core corridor_dispersions nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)
if(CORRIDOR_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(corridor_montecarlo PRIVATE MPI::MPI_C)
  target_compile_definitions(corridor_montecarlo PRIVATE CORRIDOR_WITH_MPI=1)
endif()
corridor_add_library(corridor_reports reports
  PUBLIC_DEPS corridor_common corridor_h5 corridor_io Corridor::BoostMath
  nlohmann_json::nlohmann_json)

# ---------------------------------------------------------------------------
# The single executable.
# ---------------------------------------------------------------------------
file(GLOB CORRIDOR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(corridor ${CORRIDOR_CLI_SOURCES})
target_link_libraries(corridor PRIVATE corridor_core corridor_montecarlo corridor_reports
  CLI11::CLI11 nlohmann_json::nlohmann_json)
corridor_apply_warnings(corridor)

# The example guidance plug-in (docs/plugins.md), built into build/plugins/
# where configs/campaigns/table6-1-fnpeg.yaml finds it.
add_subdirectory(examples/plugins/fnpeg)
set_target_properties(corridor_fnpeg PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
corridor_apply_warnings(corridor_fnpeg)

# cmake --install: corridor, the plug-in headers and the package config.
include(CorridorInstall)

# ---------------------------------------------------------------------------
# Tests and benchmarks mirror the source tree.
# ---------------------------------------------------------------------------
if(CORRIDOR_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(CORRIDOR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(CORRIDOR_FUZZ)
  add_subdirectory(scripts/fuzz)
endif()
