#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (g++; -DSFX_SANITIZE=ON adds
# -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined, so any UB
# fails its test; optimized at -O1 to keep the CGAL-heavy build short; in the units that include
# CGAL, UBSan's null/alignment/object-size/vptr checks are off, see framework/CMakeLists.txt). Runs every test except those labelled `dataset` (the SHREC meshes are too slow
# under ASan); the labels that run are unit, plugins and integration.
#
#   scripts/sanitize.sh                     # build everything, run ctest -LE dataset
#   scripts/sanitize.sh --reduced           # CI: only the framework-level tests (see below)
#   scripts/sanitize.sh --build-dir DIR     # default build-sanitize
#   scripts/sanitize.sh --cgal-objects-from build
#                                           # CI: link the CGAL units' objects, uninstrumented, from
#                                           # that Release tree of this checkout instead of compiling
#                                           # them (-DSFX_SANITIZE_CGAL_OBJECTS_FROM, see
#                                           # framework/CMakeLists.txt); saves ~40% of the build
#
# --reduced (the CI set) builds and runs the tests of the code that reads untrusted input and of
# the executor: the fuzz seed/regression replay, unit tests of mesh, persistence, cache,
# experiment, registry, graph, retrieval,
# and the integration tests pipeline, cli, plugin_faults and interrupt (tests of executables
# not built are registered by ctest as <target>_NOT_BUILT and skipped with -E). It leaves out the
# per-plugin geometry tests (tests/plugins), synth and report, whose CGAL-heavy code under ASan
# takes most of the time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build="build-sanitize"
reduced=0
cgal_objects=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --reduced) reduced=1 ;;
    --build-dir) build="$2"; shift ;;
    --cgal-objects-from) cgal_objects="$(cd "$2" && pwd)"; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

start=$(date +%s)
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DSFX_SANITIZE=ON -DSFX_WERROR=ON -DSFX_BUILD_BENCH=OFF \
  -DSFX_SANITIZE_CGAL_OBJECTS_FROM="$cgal_objects" ${SFX_CMAKE_ARGS:-} > "$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }

# halt_on_error: the first report fails the test; detect_leaks: leaks are reports too.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

if [[ $reduced == 1 ]]; then
  tests=(test_fuzz_replay test_mesh test_persistence test_cache test_experiment_config test_registry test_graph test_graph_codec
         test_retrieval test_pipeline test_cli test_plugin_faults test_interrupt)
  # Only the executables that exist in this tree (folders come and go).
  available=$(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([a-z_0-9-]*\).*/\1/p')
  targets=()
  for t in "${tests[@]}"; do grep -qx "$t" <<< "$available" && targets+=("$t"); done
  nice cmake --build "$build" --target "${targets[@]}" -j2
  echo "sanitize: build took $(( $(date +%s) - start )) s"
  ctest --test-dir "$build" -LE 'dataset|report' -j2 --output-on-failure --timeout 600 -E '_NOT_BUILT' ||
    { echo "sanitize: FAILED after $(( $(date +%s) - start )) s" >&2; exit 1; }
else
  nice cmake --build "$build" -j2
  echo "sanitize: build took $(( $(date +%s) - start )) s"
  ctest --test-dir "$build" -LE dataset -j2 --output-on-failure --timeout 900 ||
    { echo "sanitize: FAILED after $(( $(date +%s) - start )) s" >&2; exit 1; }
fi
echo "sanitize: build + tests took $(( $(date +%s) - start )) s"
