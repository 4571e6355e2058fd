#!/bin/bash
# Installs this build into a temporary prefix, builds the example FNPEG
# plug-in out of the tree against the installed package
# (find_package(Corridor)), and flies a 2-trial campaign with the installed
# corridor. Usage: install_test.sh BUILD_DIR (run by ctest as
# install.PluginOutOfTree).
set -euo pipefail
build_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log"
test -x "$prefix/bin/corridor"
test -f "$prefix/include/corridor/guidance_plugin.h"
test -f "$prefix/include/corridor/guidance_plugin.hpp"
test -f "$prefix/lib/cmake/Corridor/CorridorConfig.cmake"

# The example, copied out of the installed share/ folder to an empty one.
mkdir "$work/fnpeg"
cp "$prefix/share/corridor/examples/plugins/fnpeg/"* "$work/fnpeg/"
cmake -S "$work/fnpeg" -B "$work/fnpeg/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/fnpeg/build" > "$work/build.log"
test -f "$work/fnpeg/build/libcorridor_fnpeg.so"

cat > "$work/campaign.yaml" <<YAML
name: out-of-tree
mission: $prefix/share/corridor/configs/missions/rlv-entry.yaml
guidance:
  mode: plugin
  library: fnpeg/build/libcorridor_fnpeg.so     # relative to this file
  cycles: 40
  settings: {final_bank_deg: 40.0, final_speed_m_s: 900.0}
trials: 2
seed: 1
dispersions:
  density: {distribution: uniform, min: -5, max: 5, unit: percent}
YAML
"$prefix/bin/corridor" run "$work/campaign.yaml" --out "$work/out.h5" --threads 1 --quiet \
  > "$work/run.log"
grep -q "2 of 2 stored (2 flown now, 0 failed)" "$work/run.log" || { cat "$work/run.log"; exit 1; }
echo "installed, built out of tree and flown: ok"
