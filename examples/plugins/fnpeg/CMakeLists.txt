# The FNPEG-family predictor-corrector guidance plug-in (docs/plugins.md).
#
# Out of the Corridor tree, against an installed Corridor:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/corridor/prefix
#   cmake --build build
# In the tree, the top-level CMakeLists.txt adds this folder.
cmake_minimum_required(VERSION 3.22)
project(corridor_fnpeg LANGUAGES CXX)

if(NOT TARGET Corridor::guidance_plugin)
  find_package(Corridor REQUIRED)
endif()
find_package(nlohmann_json 3 REQUIRED)

add_library(corridor_fnpeg MODULE fnpeg.cc)
target_link_libraries(corridor_fnpeg PRIVATE Corridor::guidance_plugin nlohmann_json::nlohmann_json)
target_compile_features(corridor_fnpeg PRIVATE cxx_std_17)
set_target_properties(corridor_fnpeg PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "lib")
