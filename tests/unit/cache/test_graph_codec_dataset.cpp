// The skeletal-graph codec on the SHREC 2007 meshes of about 20k faces with f1 (distance from the
// surface barycenter): bit-exact round trips, identical φ, and the sizes and times the decision to
// cache whole graphs rests on (printed).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <sfx/cache/graph_codec.hpp>
#include <sfx/error.hpp>
#include <sfx/geometry/mesh_context.hpp>
#include <sfx/geometry/mesh_geometry.hpp>
#include <sfx/graph/skeleton.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "graph_codec_test_util.hpp"

using namespace sfx;
using namespace sfx_codec_test;

namespace {

// Files of stats.csv with `lo` <= faces <= `hi`.
std::vector<std::string> meshes_with_faces(std::size_t lo, std::size_t hi) {
  std::ifstream in(std::string(SFX_DATASET_DIR) + "/stats.csv");
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  REQUIRE(line.rfind("file,class,vertices,faces", 0) == 0);
  std::vector<std::string> files;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() >= 4);
    const auto faces = std::stoul(cells[3]);
    if (faces >= lo && faces <= hi) files.push_back(cells[0]);
  }
  return files;
}

// Seconds per call of `f`: the best of `repeats` timings (the least disturbed by other processes).
template <class F>
double best_seconds(int repeats, F f) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

TEST_CASE("graphs of 20k-face SHREC meshes round-trip bit-exactly, with sizes and times", "[graph_codec][dataset]") {
  const auto files = meshes_with_faces(19000, 21000);
  REQUIRE(files.size() >= 20);
  std::vector<double> raw_kb, stored_kb, ratio, build_ms, encode_ms, decode_ms;
  std::size_t compressed = 0;
  std::ostringstream table;
  table << std::fixed << std::setprecision(2);
  for (const auto& file : files) {
    INFO(file);
    const std::string path = std::string(SFX_DATASET_DIR) + "/" + file;
    TriangleMesh mesh;
    try {
      mesh = load_mesh(path);
    } catch (const MeshError&) {
      // A few meshes have zero-area faces the loader refuses; the graph does not need their area.
      mesh = triangulate(read_polygon_soup(path));
      normalize(mesh);
    }
    const Vec3 center = surface_barycenter(mesh);  // f1, as the barycenter-distance plugin computes it
    ScalarField f;
    for (const auto& p : mesh.vertices) f.values.push_back(distance(p, center));

    SkeletalGraph graph;
    const double build = best_seconds(3, [&] { graph = build_skeletal_graph(mesh, f); });
    std::string bytes;
    const double encode = best_seconds(5, [&] { bytes = encode_skeletal_graph(graph); });
    SkeletalGraph back;
    const double decode = best_seconds(5, [&] { back = decode_skeletal_graph(bytes, mesh.vertex_count()); });

    CHECK(first_difference(graph, back) == "");
    CHECK(encode_skeletal_graph(back) == bytes);
    const LazyMeshContext context(mesh);
    const auto before = all_measures(mesh, f, graph, &context), after = all_measures(mesh, f, back, &context);
    REQUIRE(before.size() == after.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      INFO(before[i].first);
      REQUIRE(before[i].second.size() == after[i].second.size());
      CHECK(std::memcmp(before[i].second.data(), after[i].second.data(), before[i].second.size() * sizeof(double)) ==
            0);
    }

    const std::size_t raw = payload_of(bytes).size();
    compressed += is_compressed(bytes);
    raw_kb.push_back(raw / 1024.0);
    stored_kb.push_back(bytes.size() / 1024.0);
    ratio.push_back(double(bytes.size()) / double(raw));
    build_ms.push_back(build * 1e3);
    encode_ms.push_back(encode * 1e3);
    decode_ms.push_back(decode * 1e3);
    table << "  " << std::left << std::setw(18) << file << std::right << std::setw(7) << mesh.face_count()
          << std::setw(6) << graph.node_count() << std::setw(6) << graph.arc_count() << std::setw(10) << raw_kb.back()
          << std::setw(10) << stored_kb.back() << std::setw(8) << build_ms.back() << std::setw(8) << encode_ms.back()
          << std::setw(8) << decode_ms.back() << "\n";
  }
  std::cout << "skeletal graph codec, f1, 15 levels, " << files.size() << " SHREC meshes of 19k-21k faces\n"
            << "  file                 faces nodes  arcs  raw (KB) stored(KB) build ms encode decode\n"
            << table.str() << std::fixed << std::setprecision(2) << "  median: raw " << median(raw_kb) << " KB, stored "
            << median(stored_kb) << " KB (" << median(ratio) * 100 << "% of raw; " << compressed << "/" << files.size()
            << " compressed), build " << median(build_ms) << " ms, encode " << median(encode_ms) << " ms, decode "
            << median(decode_ms) << " ms\n";
}
