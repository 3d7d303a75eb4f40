#!/usr/bin/env bash
# Runs every benchmark and prints one table.
#   bench/run_all.sh [BUILD_DIR] [--quick]
# Per stage (load+validate, mapping, skeleton+measuring+size functions, distance matrices,
# evaluation) on the real dataset ../shared/datasets/shrec07-watertight, peers (GUDHI, Hera)
# beside sfx for distances and H0 persistence, the full 400 × 4 × 12 sweep cold and cached with
# its peak RSS.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
quick="${2:-}"
bin="$build/bin"
out="$(mktemp -d)"

echo "== bench_mapping: mapping functions beside load+validate (per model) =="
"$bin/bench_mapping" $quick
echo
echo "== bench_distances: matching distance, size functions, matrices vs Hera and GUDHI =="
"$bin/bench_distances" $quick
echo
config="$here/configs/paper/shrec07-full-sweep.yaml"
[ -n "$quick" ] && config="$here/configs/demo.yaml"
echo "== sfx run $(basename "$config"): cold, then cached =="
for pass in cold cached; do
  /usr/bin/time -f "%e %M" -o "$out/time.$pass" "$bin/sfx" run "$config" --quiet --out "$out/run" > /dev/null 2>&1 || true
  cp "$out/run/results.json" "$out/results.$pass.json"
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
r = json.load(open(f"{out}/results.cold.json"))
cold = open(f"{out}/time.cold").read().split()
cached = open(f"{out}/time.cached").read().split()
n = len(r["dataset"]["models"]); d = len(r["descriptors"])
print(f"{'models':>28}: {n}   descriptors: {d}   failures: {len(r['failures'])}")
print(f"{'cold run (wall)':>28}: {float(cold[0]):8.2f} s   peak RSS {int(cold[1])/1024:7.1f} MB")
print(f"{'cached rerun (wall)':>28}: {float(cached[0]):8.2f} s   peak RSS {int(cached[1])/1024:7.1f} MB   ratio {float(cached[0])/max(1e-9,float(cold[0])):.3f}")
for k, v in r["timings"].items():
    print(f"{'stage ' + k + ' (cold run)':>28}: {v:8.3f} s")
bytes_ = [x["mean_descriptor_bytes"] for x in r["descriptors"]]
print(f"{'bytes per size function':>28}: mean {sum(bytes_)/len(bytes_):.0f}, max {max(bytes_):.0f}")
PY
rm -rf "$out"
