# Time and throughput per stage vs mesh size (real meshes subdivided to ~10k, 100k, 1M faces) and
# distance-matrix time vs number of models.
add_executable(bench_scaling bench_scaling.cpp)
sfx_bench_uses_plugins(bench_scaling)
sfx_bench_smoke(bench_scaling)
