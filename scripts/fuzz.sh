#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (a build folder of their own) and runs
# each for a fixed time, starting from the seed corpora in tests/fuzz/corpus/<target>/.
#
#   scripts/fuzz.sh                 # the documented longer run: 30 min per target, side by side
#   scripts/fuzz.sh --smoke         # CI: 30 s per target (30 s in all)
#   scripts/fuzz.sh --seconds 600 --target fuzz_mesh
#   scripts/fuzz.sh --build-only
#
# New inputs go to <build>/corpus/<target>/ (never into the repository: copy a finding into
# tests/fuzz/corpus/ by hand once it is fixed), crashes to <build>/artifacts/<target>/.
# Prints the executions per target; exits 1 if any target found a crash, leak, hang or UB.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

seconds=1800
targets=(fuzz_mesh fuzz_experiment fuzz_diagram)
build="${SFX_FUZZ_BUILD:-build-fuzz}"
build_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --smoke) seconds=30 ;;
    --seconds) seconds="$2"; shift ;;
    --target) targets=("$2"); shift ;;
    --build-dir) build="$2"; shift ;;
    --build-only) build_only=1 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for t in "${targets[@]}"; do
  [[ -d "tests/fuzz/corpus/$t" ]] || { echo "fuzz.sh: unknown target '$t' (fuzz_mesh, fuzz_experiment, fuzz_diagram)" >&2; exit 2; }
done
command -v clang++ > /dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 1; }

start=$(date +%s)
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSFX_FUZZ=ON \
  -DSFX_BUILD_TESTS=OFF -DSFX_BUILD_BENCH=OFF -DSFX_WERROR=ON > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
nice cmake --build "$build" --target "${targets[@]}" -j2
echo "fuzz: build took $(( $(date +%s) - start )) s"
[[ $build_only == 1 ]] && exit 0

# The targets run side by side (one process each; on 2 cores the 3 smoke runs take 30 s of wall
# time instead of 90). Each writes its summary line and exit status to files read afterwards.
run_target() {
  local t="$1" corpus="$build/corpus/$1" artifacts="$build/artifacts/$1" log="$build/$1.log" rc=0
  mkdir -p "$corpus" "$artifacts"
  local dict=()
  [[ -f "tests/fuzz/$t.dict" ]] && dict=(-dict="tests/fuzz/$t.dict")
  # -timeout: one input running longer than 10 s is a hang; -rss_limit_mb: runaway allocation.
  # TMPDIR: fuzz_mesh writes its .gz inputs there.
  TMPDIR="$build" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    nice "$build/bin/$t" "$corpus" "tests/fuzz/corpus/$t" "${dict[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" > "$log" 2>&1 || rc=$?
  local runs cov line
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 || true)
  line="$t: $runs executions in ${seconds} s, ${cov:-cov: ?}, corpus $(ls "$corpus" | wc -l) inputs"
  [[ $rc -ne 0 ]] && line="$line: FOUND A PROBLEM (exit $rc), see $log and $artifacts/"
  printf '%s\n' "$line" > "$build/$t.line"
  echo "$rc" > "$build/$t.rc"
}

pids=()
for t in "${targets[@]}"; do
  rm -f "$build/$t.line" "$build/$t.rc"
  run_target "$t" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || true; done

status=0
summary=""
for t in "${targets[@]}"; do
  rc=$(cat "$build/$t.rc" 2>/dev/null || echo 1)
  line=$(cat "$build/$t.line" 2>/dev/null || echo "$t: did not report (see $build/$t.log)")
  if [[ $rc -ne 0 ]]; then
    status=1
    grep -E 'ERROR|SUMMARY|runtime error|fuzz_diagram:|uncaught|deadly signal|timeout' "$build/$t.log" | head -20 >&2 || true
  fi
  echo "fuzz: $line"
  summary+="$line"$'\n'
done
echo "fuzz: total $(( $(date +%s) - start )) s"
printf '%s' "$summary" > "$build/summary.txt"
exit $status
