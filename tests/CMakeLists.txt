# One GoogleTest executable per folder; tests/X/Y_test.cc tests X/Y.cc.
corridor_add_test_dir(test_core_common tests/core/common corridor_common)
corridor_add_test_dir(test_core_models tests/core/models corridor_models)
corridor_add_test_dir(test_core_plant tests/core/plant corridor_plant)
corridor_add_test_dir(test_core_mission tests/core/mission corridor_mission)
corridor_add_test_dir(test_core_solver tests/core/solver corridor_solver)
corridor_add_test_dir(test_core_scp tests/core/scp corridor_scp)
corridor_add_test_dir(test_core_guidance tests/core/guidance corridor_guidance corridor_dispersions)
corridor_add_test_dir(test_core_setup tests/core/setup corridor_setup)
corridor_add_test_dir(test_core_io tests/core/io corridor_io)
corridor_add_test_dir(test_core_h5 tests/core/h5 corridor_h5)
corridor_add_test_dir(test_dispersions tests/dispersions corridor_dispersions)
corridor_add_test_dir(test_montecarlo tests/montecarlo corridor_montecarlo)
corridor_add_test_dir(test_reports tests/reports corridor_reports)
corridor_add_test_dir(test_cli tests/cli corridor_core corridor_reports nlohmann_json::nlohmann_json)
# The unit tests of cli/flight_json.cc, cli/output.cc and cli/flight_file.cc
# compile those sources in (the corridor executable is their only other user).
target_sources(test_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli/flight_json.cc
  ${CMAKE_SOURCE_DIR}/cli/output.cc ${CMAKE_SOURCE_DIR}/cli/flight_file.cc)
corridor_add_test_dir(test_include_corridor tests/include/corridor Corridor::guidance_plugin)
corridor_add_test_dir(test_examples_plugins_fnpeg tests/examples/plugins/fnpeg corridor_guidance)

# Guidance plug-ins for the tests of core/guidance/plugin_law.cc: a working
# one (C++, through the shim) and two broken ones (C), built into
# build/plugins/ beside the example (tests find them next to CORRIDOR_BINARY).
add_library(corridor_test_plugin MODULE core/guidance/plugins/test_law.cc)
target_link_libraries(corridor_test_plugin PRIVATE Corridor::guidance_plugin
  nlohmann_json::nlohmann_json)
corridor_apply_warnings(corridor_test_plugin)
set(CORRIDOR_TEST_PLUGINS corridor_test_plugin)
foreach(broken wrong_version missing_symbol)
  add_library(corridor_test_plugin_${broken} MODULE core/guidance/plugins/${broken}.c)
  target_link_libraries(corridor_test_plugin_${broken} PRIVATE Corridor::guidance_plugin)
  target_compile_options(corridor_test_plugin_${broken} PRIVATE -Wall -Wextra -Werror)
  list(APPEND CORRIDOR_TEST_PLUGINS corridor_test_plugin_${broken})
endforeach()
set_target_properties(${CORRIDOR_TEST_PLUGINS} PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
target_link_libraries(test_core_guidance PRIVATE Corridor::guidance_plugin)
foreach(t test_core_guidance test_montecarlo test_cli test_examples_plugins_fnpeg)
  add_dependencies(${t} ${CORRIDOR_TEST_PLUGINS} corridor_fnpeg)
endforeach()

# The tests that run the corridor binary (CORRIDOR_BINARY) need it built.
foreach(t test_cli test_montecarlo test_reports)
  add_dependencies(${t} corridor)
endforeach()

# cmake --install into a temporary prefix, the example plug-in built out of
# tree against it with find_package(Corridor), and flown (about 30 s).
add_test(NAME install.PluginOutOfTree
         COMMAND ${CMAKE_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.PluginOutOfTree PROPERTIES LABELS install TIMEOUT 300)
