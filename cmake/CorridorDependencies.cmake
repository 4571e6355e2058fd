# Finds every external dependency and fails early with a message that says
# which Debian package provides a missing one (scripts/setup.sh installs all).

function(corridor_require found name package)
  if(NOT ${found})
    message(FATAL_ERROR
      "Corridor needs ${name}, which was not found. Install it with "
      "'apt-get install ${package}' or run scripts/setup.sh as root.")
  endif()
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
corridor_require(Eigen3_FOUND "Eigen >= 3.4" libeigen3-dev)

find_package(SUNDIALS 6.0 QUIET)
corridor_require(SUNDIALS_FOUND "SUNDIALS >= 6.0 (CVODE)" libsundials-dev)

find_package(TBB 2021 QUIET)
corridor_require(TBB_FOUND "oneTBB >= 2021" libtbb-dev)

find_package(yaml-cpp 0.7 QUIET)
corridor_require(yaml-cpp_FOUND "yaml-cpp >= 0.7" libyaml-cpp-dev)

find_package(nlohmann_json 3.10 QUIET)
corridor_require(nlohmann_json_FOUND "nlohmann-json >= 3.10" nlohmann-json3-dev)

find_package(CLI11 2.1 QUIET)
corridor_require(CLI11_FOUND "CLI11 >= 2.1" libcli11-dev)

find_package(fmt 9 QUIET)
corridor_require(fmt_FOUND "fmt >= 9" libfmt-dev)

# HDF5 (C library only; Corridor has its own RAII layer).
find_package(HDF5 1.10 QUIET COMPONENTS C)
corridor_require(HDF5_FOUND "HDF5 >= 1.10 (C)" libhdf5-dev)
add_library(Corridor::HDF5 INTERFACE IMPORTED)
target_include_directories(Corridor::HDF5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(Corridor::HDF5 INTERFACE ${HDF5_LIBRARIES})
target_compile_definitions(Corridor::HDF5 INTERFACE ${HDF5_DEFINITIONS})

# SuiteSparse 5.x ships no CMake package: find the pieces the solver uses.
find_path(SUITESPARSE_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse)
find_library(SUITESPARSE_AMD_LIB amd)
find_library(SUITESPARSE_CAMD_LIB camd)
find_library(SUITESPARSE_LDL_LIB ldl)
find_library(SUITESPARSE_CHOLMOD_LIB cholmod)
find_library(SUITESPARSE_CONFIG_LIB suitesparseconfig)
foreach(v SUITESPARSE_INCLUDE_DIR SUITESPARSE_AMD_LIB SUITESPARSE_CAMD_LIB SUITESPARSE_LDL_LIB
          SUITESPARSE_CHOLMOD_LIB SUITESPARSE_CONFIG_LIB)
  if(${v})
    set(_ok TRUE)
  else()
    set(_ok FALSE)
  endif()
  corridor_require(_ok "SuiteSparse (${v})" libsuitesparse-dev)
endforeach()
if(EXISTS ${SUITESPARSE_INCLUDE_DIR}/SuiteSparse_config.h)
  file(STRINGS ${SUITESPARSE_INCLUDE_DIR}/SuiteSparse_config.h _ss_major
       REGEX "#define SUITESPARSE_MAIN_VERSION")
  string(REGEX MATCH "[0-9]+" SUITESPARSE_MAJOR "${_ss_major}")
  if(SUITESPARSE_MAJOR LESS 5)
    message(FATAL_ERROR "Corridor needs SuiteSparse >= 5, found ${SUITESPARSE_MAJOR}")
  endif()
endif()
add_library(Corridor::SuiteSparse INTERFACE IMPORTED)
target_include_directories(Corridor::SuiteSparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(Corridor::SuiteSparse INTERFACE
  ${SUITESPARSE_LDL_LIB} ${SUITESPARSE_CAMD_LIB} ${SUITESPARSE_AMD_LIB}
  ${SUITESPARSE_CHOLMOD_LIB} ${SUITESPARSE_CONFIG_LIB})

if(CORRIDOR_BUILD_TESTS)
  find_package(GTest 1.10 QUIET)
  corridor_require(GTest_FOUND "GoogleTest >= 1.10" "libgtest-dev libgmock-dev")
endif()
if(CORRIDOR_BUILD_BENCHMARKS)
  find_package(benchmark 1.5 QUIET)
  corridor_require(benchmark_FOUND "Google Benchmark >= 1.5" libbenchmark-dev)
endif()
if(CORRIDOR_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  corridor_require(MPI_FOUND "MPI (OpenMPI)" "libopenmpi-dev openmpi-bin")
endif()

# Boost.Math (header-only parts: special functions and distributions).
find_path(BOOST_MATH_INCLUDE_DIR boost/math/special_functions/beta.hpp)
if(BOOST_MATH_INCLUDE_DIR)
  set(_boost_ok TRUE)
else()
  set(_boost_ok FALSE)
endif()
corridor_require(_boost_ok "Boost.Math (headers)" libboost-math-dev)
add_library(Corridor::BoostMath INTERFACE IMPORTED)
target_include_directories(Corridor::BoostMath SYSTEM INTERFACE ${BOOST_MATH_INCLUDE_DIR})
