#!/usr/bin/env bash
# Runs every benchmark and prints one summary table at the end (see bench/README.md).
#
#   bench/run_all.sh [BUILD_DIR] [--quick] [--sweep-only]
#
# BUILD_DIR defaults to ./build (configured with -DSFX_BUILD_BENCH=ON, Release). --quick runs
# each bench on a small input and the demo experiment instead of the full SHREC sweep (CI smoke,
# well under a minute); timings are then rough and targets are not judged. --sweep-only runs only
# the last section (the sweep beside load-only).
#
# Sections: bench_stages (every stage on the real dataset, per model and throughput),
# bench_mapping (f1..f4 per mesh), bench_distances (matching, size functions and matrices vs
# Hera and GUDHI, random and real diagrams, differential checks), bench_scaling (stages vs mesh
# size, matrix vs number of models), then `sfx run` of the full 400 x 4 x 12 sweep cold and
# cached beside loading+validating alone, with peak RSS. The full run takes a few minutes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
quick=""
sweep_only=""
for arg in "$@"; do
  case "$arg" in
    --quick) quick="--quick" ;;
    --sweep-only) sweep_only=1 ;;
    -h|--help) sed -n 2,16p "${BASH_SOURCE[0]}"; exit 0 ;;
    *) build="$arg" ;;
  esac
done
bin="$build/bin"
for b in bench_stages bench_mapping bench_distances bench_scaling sfx; do
  [ -x "$bin/$b" ] || { echo "run_all.sh: $bin/$b not found; build with -DSFX_BUILD_BENCH=ON (target $b) or pass BUILD_DIR" >&2; exit 2; }
done
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
log="$out/log"
status=0

run() {  # run NAME ARGS...: prints the bench's own tables, keeps its summary lines
  local name="$1"; shift
  echo "== $name $* =="
  if ! "$bin/$name" "$@" $quick | tee -a "$log" | grep -v '^summary: '; then
    echo "($name reported a missed target or a difference)"; status=1
  fi
  echo
}

if [ -z "$sweep_only" ]; then
  run bench_stages
  run bench_mapping
  run bench_distances
  run bench_scaling
fi

config="$here/configs/paper/shrec07-full-sweep.yaml"
meshes=""
[ -n "$quick" ] && config="$here/configs/demo.yaml" && meshes="--meshes 36"
echo "== sfx run $(basename "$config") -j 2: cold, then cached; load+validate alone on 2 threads =="
"$bin/bench_stages" --load-only --threads 2 $meshes | tee "$out/load"
for pass in cold cached; do
  /usr/bin/time -f "%e %M" -o "$out/time.$pass" "$bin/sfx" run "$config" -j 2 --quiet --out "$out/run" \
    > "$out/run.$pass.log" 2>&1 || { echo "sfx run ($pass) failed:"; tail -5 "$out/run.$pass.log"; status=1; }
  cp "$out/run/results.json" "$out/results.$pass.json" 2>/dev/null || true
done
# The same sweep without the geodesic mappings f3 and f4 (24 descriptors): what the 5x target
# would leave for the other stages even if f3 and f4 cost nothing.
if [ -z "$quick" ]; then
  sed -e "s#root: ../../../shared#root: $here/../shared#" -e '/^  f3: /d' -e '/^  f4: /d' "$config" > "$out/no-geodesic.yaml"
  /usr/bin/time -f "%e %M" -o "$out/time.no-geodesic" "$bin/sfx" run "$out/no-geodesic.yaml" -j 2 --quiet \
    --out "$out/run-no-geodesic" > "$out/run.no-geodesic.log" 2>&1 ||
    { echo "sfx run (no geodesic) failed:"; tail -5 "$out/run.no-geodesic.log"; status=1; }
fi
python3 - "$out" "$quick" >> "$log" <<'PY'
import json, os, re, sys
out, quick = sys.argv[1], sys.argv[2]
load = float(re.search(r": ([0-9.]+) s wall", open(f"{out}/load").read()).group(1))
r = json.load(open(f"{out}/results.cold.json"))
cold = open(f"{out}/time.cold").read().split()
cached = open(f"{out}/time.cached").read().split()
n = len(r["dataset"]["models"]); d = len(r["descriptors"])
tc, tk = float(cold[0]), float(cached[0])
rss = max(int(cold[1]), int(cached[1])) / 1024
judge = lambda ok: "not judged" if quick else ("met" if ok else "MISSED")
print(f"summary: sweep: {n} models x {d} descriptors, failures | {len(r['failures'])} |  | ")
print(f"summary: sweep: load+validate only (2 threads) | {load:.2f} s |  | ")
print(f"summary: sweep: cold run -j 2 (wall) | {tc:.2f} s = {tc / load:.2f}x load | <= 5x load | {judge(tc <= 5 * load)}")
print(f"summary: sweep: cached rerun (wall) | {tk:.2f} s = {tk / tc:.3f}x cold | <= 0.10x cold | {judge(tk <= 0.1 * tc)}")
print(f"summary: sweep: peak RSS (cold, cached) | {int(cold[1]) / 1024:.0f} / {int(cached[1]) / 1024:.0f} MB | <= 1024 MB | {judge(rss <= 1024)}")
if os.path.exists(f"{out}/time.no-geodesic"):
    tn = float(open(f"{out}/time.no-geodesic").read().split()[0])
    print(f"summary: sweep without f3, f4 (f1, f2 only), cold (wall) | {tn:.2f} s = {tn / load:.2f}x load |  | ")
for k, v in r["timings"].items():
    print(f"summary: sweep stage {k} (cold, wall) | {v:.3f} s |  | ")
b = [x["mean_descriptor_bytes"] for x in r["descriptors"]]
big = max(x["max_descriptor_bytes"] for x in r["descriptors"])
small = max(x["max_compact_descriptor_bytes"] for x in r["descriptors"])
print(f"summary: sweep: bytes per size function, exact (mean, largest) | {sum(b) / len(b):.0f} / {big:.0f} B |  | ")
print(f"summary: sweep: bytes per size function, compact binary32 (largest) | {small:.0f} B | <= 1024 B | {judge(small <= 1024)}")
PY

echo
echo "== summary (${quick:-full run}) =="
python3 - "$log" <<'PY'
import sys
rows = [l[len("summary: "):].rstrip("\n").split(" | ") for l in open(sys.argv[1]) if l.startswith("summary: ")]
rows = [(r + ["", "", ""])[:4] for r in rows]
w = [max(len(r[i]) for r in rows) for i in range(4)]
head = ("figure", "measured", "target", "verdict")
w = [max(w[i], len(head[i])) for i in range(4)]
line = lambda r: "  ".join(r[i].ljust(w[i]) for i in range(4)).rstrip()
print(line(head)); print("  ".join("-" * x for x in w))
for r in rows: print(line(r))
PY
exit $status
