// Time per mesh of the descriptor plugins (default parameters) on SHREC 2007 meshes, loaded and
// normalised by sfx's loader as `sfx run` does. Not a test: prints one line per mesh.
//   bench_descriptor_plugins [mesh files...]   (default: a few SHREC 2007 meshes of 9k-55k faces)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <time.h>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "descriptor_support.hpp"

namespace {

// CPU time of this thread: on a shared machine wall time mostly measures the other users.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files(argv + 1, argv + argc);
  if (files.empty())
    for (const char* name : {"1", "2", "61", "101", "201", "305"})
      files.push_back(std::string(SFX_DATASET_DIR) + "/meshes/" + name + ".off.gz");
  try {
    std::printf("%-12s %8s %-20s %12s %12s %12s  %s\n", "mesh", "faces", "descriptor", "cpu best ms", "cpu med ms",
                "wall med ms", "checksum");
    for (const std::string& file : files) {
      const sfx::TriangleMesh mesh = sfx::load_mesh(file);
      for (const char* name : {"d2", "spherical-harmonics"}) {
        const auto descriptor = sfx::testing::make_descriptor(name);
        std::vector<double> cpu, wall, values;
        for (int run = 0; run < 5; ++run) {
          const auto start = std::chrono::steady_clock::now();
          const double cpu_start = thread_cpu_ms();
          const std::vector<double> v = sfx::testing::describe(*descriptor, mesh);
          cpu.push_back(thread_cpu_ms() - cpu_start);
          wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
          if (v.empty() || (!values.empty() && v != values)) return 1;  // deterministic
          values = v;
        }
        std::sort(cpu.begin(), cpu.end());
        std::sort(wall.begin(), wall.end());
        const std::string base = file.substr(file.find_last_of('/') + 1);
        // sum of (i + 1) v_i: compares runs and builds without printing the vectors
        double checksum = 0;
        for (std::size_t i = 0; i < values.size(); ++i) checksum += static_cast<double>(i + 1) * values[i];
        std::printf("%-12s %8zu %-20s %12.1f %12.1f %12.1f  %.17g\n", base.c_str(), mesh.face_count(), name,
                    cpu.front(), cpu[2], wall[2], checksum);
      }
    }
  } catch (const sfx::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
