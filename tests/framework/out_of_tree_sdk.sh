#!/bin/sh
# A plugin built OUT OF TREE against the INSTALLED SDK runs inside a graph:
#   1. install the estgraph build tree into a temporary prefix (SDK, CMake package, host, plugins,
#      plugin template);
#   2. copy the installed template, configure it with find_package(estgraph) against that prefix,
#      build it and install it into a second, third-party prefix;
#   3. run the template's example graph with the INSTALLED estgraph, finding the plugin through
#      ESTGRAPH_PLUGIN_PATH, and check its metrics; then again through the graph's plugin_paths;
#   4. configure and build the template against the BUILD TREE (-Destgraph_DIR=<build>) and run
#      it with the build tree's host: the same metrics.
# Usage: out_of_tree_sdk.sh <build dir> [cmake]   (the build must be complete: it is installed)
set -eu
BUILD=$1
CMAKE=${2:-cmake}
# Outside the build tree on purpose: an installed estgraph must work without it.
WORK=$(mktemp -d "${TMPDIR:-/tmp}/estgraph-out-of-tree.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
step() { printf '== %s\n' "$*"; }
fail() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }

PREFIX=$WORK/prefix
step "install $BUILD into $PREFIX"
"$CMAKE" --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log" 2>&1 || {
  tail -5 "$WORK/install.log"
  fail "cmake --install $BUILD failed: this test installs the whole build, so build every target first"; }
for f in bin/estgraph lib/cmake/estgraph/estgraphConfig.cmake lib/cmake/estgraph/EstgraphPlugin.cmake \
         include/estgraph/plugin.hpp include/estgraph/version.hpp share/estgraph/plugin-template/CMakeLists.txt; do
  test -e "$PREFIX/$f" || fail "the install lacks $f"
done
ESTGRAPH=$PREFIX/bin/estgraph

step "the installed host runs from its prefix (libraries and built-in plugins)"
ldd "$ESTGRAPH" | grep -Eq "=> $PREFIX(/bin/\.\.)?/lib/libestgraph_framework" || { ldd "$ESTGRAPH"; fail "estgraph does not load the installed framework library"; }
"$ESTGRAPH" plugins > "$WORK/plugins.txt"
grep -q "$PREFIX/lib/estgraph/plugins/filter_kalman.so" "$WORK/plugins.txt" || { cat "$WORK/plugins.txt"; fail "installed built-in plugins not found"; }
if grep -q "$BUILD" "$WORK/plugins.txt"; then cat "$WORK/plugins.txt"; fail "the installed host uses the build tree's plugins"; fi

step "no empty RUNPATH entry (the current directory) in the installed files"
"$(dirname "$0")/runpath_check.sh" "$PREFIX" > "$WORK/runpath.log" || { cat "$WORK/runpath.log"; fail "an installed file searches the current directory for libraries"; }

step "configure, build and install the template against the installed SDK"
cp -r "$PREFIX/share/estgraph/plugin-template" "$WORK/my-plugin"
"$CMAKE" -S "$WORK/my-plugin" -B "$WORK/my-plugin-build" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release \
  > "$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; fail "configure"; }
"$CMAKE" --build "$WORK/my-plugin-build" -j2 > "$WORK/build.log" 2>&1 || { cat "$WORK/build.log"; fail "build"; }
"$CMAKE" --install "$WORK/my-plugin-build" --prefix "$WORK/thirdparty" > "$WORK/install-plugin.log" 2>&1 \
  || { cat "$WORK/install-plugin.log"; fail "install the plugin"; }
PLUGINS=$WORK/thirdparty/lib/estgraph/plugins
test -f "$PLUGINS/sink_template_counter.so" || fail "plugin not installed in $PLUGINS"
if grep -rq "$BUILD" "$WORK/my-plugin-build/CMakeCache.txt"; then fail "the template was configured against the build tree"; fi

step "estgraph describe sink.template_counter (through ESTGRAPH_PLUGIN_PATH)"
ESTGRAPH_PLUGIN_PATH=$PLUGINS "$ESTGRAPH" describe sink.template_counter | tee "$WORK/describe.txt"
grep -q "library: $PLUGINS/sink_template_counter.so" "$WORK/describe.txt" || fail "describe shows the wrong library"
grep -q 'file_suffix: string, default "_counts.csv"' "$WORK/describe.txt" || fail "describe lacks the schema"

step "run the template's example graph"
cd "$WORK"
ESTGRAPH_PLUGIN_PATH=$PLUGINS "$ESTGRAPH" run my-plugin/example.yaml --out results --threads 2
CSV=$WORK/results/metrics.csv
head -1 "$CSV" | grep -q "counter.data.measurements" || { cat "$CSV"; fail "metrics.csv lacks counter.data.measurements"; }
# 40 epochs, a measurement every 2nd one: 40 and 20 in every one of the 4 runs.
COLUMNS=$(head -1 "$CSV" | tr ',' '\n' | grep -n -x -e counter.data.epochs -e counter.data.measurements | cut -d: -f1 | tr '\n' ' ')
set -- $COLUMNS
ROWS=$(tail -n +2 "$CSV" | awk -F, -v e="$1" -v m="$2" '$e == 40 && $m == 20' | wc -l)
test "$ROWS" -eq 4 || { cat "$CSV"; fail "expected 4 runs with 40 epochs and 20 measurements"; }
test -f "$WORK/results/runs/run-0003/data_counts.csv" || fail "the plugin's per-run file is missing"
test -f "$WORK/results/counter_campaign.csv" || fail "the plugin's summarize() output is missing"
grep -q "$PLUGINS/sink_template_counter.so" "$WORK/results/resolved.yaml" || fail "resolved.yaml does not name the plugin library"

step "the template's model plugin (ranges to anchors from a file) against estgraph's model.range_bearing"
test -f "$PLUGINS/model_template_ranges.so" || fail "model plugin not installed in $PLUGINS"
ESTGRAPH_PLUGIN_PATH=$PLUGINS "$ESTGRAPH" run my-plugin/ranges_example.yaml --out ranges --quiet
RCSV=$WORK/ranges/metrics.csv
column() { head -1 "$RCSV" | tr ',' '\n' | grep -n -x "$1" | cut -d: -f1; }
LL=$(awk -F, -v c="$(column metrics.filter.log_likelihood)" 'NR == 2 {print $c}' "$RCSV")
LL_RB=$(awk -F, -v c="$(column metrics.filter_rb.log_likelihood)" 'NR == 2 {print $c}' "$RCSV")
LL_SIDE=$(awk -F, -v c="$(column metrics.filter_side.log_likelihood)" 'NR == 2 {print $c}' "$RCSV")
NEES=$(awk -F, -v c="$(column metrics.smoother.mean_nees)" 'NR == 2 {print $c}' "$RCSV")
echo "log-likelihood: template model $LL, model.range_bearing $LL_RB, template model with side data $LL_SIDE; smoothed mean NEES $NEES"
# The same filter on the same data through two independently written models: equal to rounding.
awk -v a="$LL" -v b="$LL_RB" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(a == a && s > 1 && d <= 1e-9 * s) }' \
  || { cat "$RCSV"; fail "the template model's log-likelihood differs from model.range_bearing's"; }
# The anchors joined to each range from a table file (side_data) instead of the parameter.
awk -v a="$LL_SIDE" -v b="$LL" 'BEGIN { exit !(a == b) }' \
  || { cat "$RCSV"; fail "the template model with anchors as side data differs from the one with the anchors parameter"; }
# 60 epochs, 4 states: the mean NEES of a consistent smoother is 4 within a few units.
awk -v n="$NEES" 'BEGIN { exit !(n > 1 && n < 10) }' || { cat "$RCSV"; fail "the smoother's mean NEES is not plausible"; }

step "the same through the graph's plugin_paths"
sed "s|^nodes:|plugin_paths: [thirdparty/lib/estgraph/plugins]\nnodes:|" my-plugin/example.yaml > "$WORK/with_paths.yaml"
"$ESTGRAPH" run "$WORK/with_paths.yaml" --out results2 --quiet
cmp "$WORK/results/metrics.csv" "$WORK/results2/metrics.csv" || fail "plugin_paths run differs"
step "the template against the build tree (find_package with estgraph_DIR=$BUILD)"
cp -r "$PREFIX/share/estgraph/plugin-template" "$WORK/tree-plugin"
"$CMAKE" -S "$WORK/tree-plugin" -B "$WORK/tree-plugin-build" -Destgraph_DIR="$BUILD" -DCMAKE_BUILD_TYPE=Release \
  > "$WORK/tree-configure.log" 2>&1 || { cat "$WORK/tree-configure.log"; fail "configure against the build tree"; }
"$CMAKE" --build "$WORK/tree-plugin-build" -j2 > "$WORK/tree-build.log" 2>&1 || { cat "$WORK/tree-build.log"; fail "build against the build tree"; }
grep -Eq "^estgraph_DIR:[A-Z]+=$BUILD/?$" "$WORK/tree-plugin-build/CMakeCache.txt" || fail "not configured against the build tree"
test -f "$WORK/tree-plugin-build/sink_template_counter.so" || fail "no plugin built against the build tree"
ldd "$WORK/tree-plugin-build/sink_template_counter.so" | grep -q "=> $BUILD.*libestgraph_sdk" \
  || { ldd "$WORK/tree-plugin-build/sink_template_counter.so"; fail "the plugin does not use the build tree's SDK"; }
"$BUILD/bin/estgraph" run my-plugin/example.yaml --plugin-path "$WORK/tree-plugin-build" --out results3 --quiet
cmp "$WORK/results/metrics.csv" "$WORK/results3/metrics.csv" || fail "the build-tree plugin's run differs"
echo "out-of-tree plugin OK"
