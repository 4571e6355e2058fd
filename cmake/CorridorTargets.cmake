# Helpers that give every Corridor target the same warnings, sanitizers and
# layout conventions.

function(corridor_apply_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(CORRIDOR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CORRIDOR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    # GCC's instrumentation makes -Wmaybe-uninitialized report variables
    # inside libstdc++'s std::function and std::regex (config_node.cc) that
    # are initialized; with -Werror that stopped the sanitizer build.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()

# corridor_add_library(NAME DIR [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds every *.cc directly inside DIR into a static library NAME. Headers are
# included by their path from the repository root ("core/models/atmosphere.h").
function(corridor_add_library name dir)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cc)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    corridor_apply_warnings(${name})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
endfunction()

# corridor_add_test_dir(NAME DIR DEPS ...)
# One GoogleTest executable per test folder (tests/core/models -> test_core_models),
# registered with CTest test by test.
function(corridor_add_test_dir name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CORRIDOR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    CORRIDOR_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    CORRIDOR_BINARY="$<TARGET_FILE:corridor>")
  corridor_apply_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${name})
endfunction()

# corridor_add_bench_dir(NAME DIR DEPS ...)
function(corridor_add_bench_dir name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*_bench.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE CORRIDOR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             CORRIDOR_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
  corridor_apply_warnings(${name})
endfunction()
