# Every pipeline stage on the real dataset: load+validate, the 4 mappings, G^f, the 12 measuring
# functions, size functions, the 48 distance matrices and their evaluation.
add_executable(bench_stages bench_stages.cpp)
sfx_bench_uses_plugins(bench_stages)
sfx_bench_smoke(bench_stages)
