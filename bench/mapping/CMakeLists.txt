# Mapping functions f1..f4 on real meshes beside load+validate of the same mesh.
add_executable(bench_mapping bench_mapping.cpp)
sfx_bench_uses_plugins(bench_mapping)
sfx_bench_smoke(bench_mapping)
