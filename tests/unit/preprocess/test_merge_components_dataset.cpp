// components: {policy: merge-by-hull} on real SHREC 2007 meshes: a small sphere just beside the
// model, and the extra shells of degrade's split-components, are joined into one valid closed
// surface of the model's genus; max_gap decides exactly at the measured gap.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <sfx/error.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "preprocess_checks.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {

TriangleMesh shrec(int id) {
  return load_mesh(std::string(SFX_DATASET_DIR) + "/meshes/" + std::to_string(id) + ".off.gz");
}

MeshLoadOptions raw() {
  MeshLoadOptions o;
  o.normalize = false;
  return o;
}

PreprocessStep merge(double max_gap = 0.1) {
  return step("components", params({{"policy", std::string("merge-by-hull")}, {"max_gap", max_gap}}));
}

double min_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : a)
    for (const Vec3& q : b) best = std::min(best, distance(p, q));
  return best;
}

}  // namespace

TEST_CASE("SHREC merge-by-hull: a small sphere beside the model is bridged to it") {
  for (const int id : {125, 34}) {  // octopus (2682 faces, genus 0), cup (19204 faces, genus 1)
    INFO("model " << id);
    const TriangleMesh model = shrec(id);
    // load_mesh puts the model in the unit sphere. A sphere of radius 0.06 centred 0.08 beyond
    // the vertex of largest x: every model vertex is at least 0.02 from it.
    const Vec3 tip = *std::max_element(model.vertices.begin(), model.vertices.end(),
                                       [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
    Similarity place;
    place.translation = tip + Vec3{0.08, 0, 0};
    const TriangleMesh ball = transformed(icosphere(3, 0.06), place);
    PolygonSoup soup = soup_of(model);
    const auto base = static_cast<VertexId>(soup.vertices.size());
    soup.vertices.insert(soup.vertices.end(), ball.vertices.begin(), ball.vertices.end());
    for (const Triangle& t : ball.triangles) soup.faces.push_back({base + t[0], base + t[1], base + t[2]});

    PreprocessReport report;
    const auto start = std::chrono::steady_clock::now();
    const TriangleMesh merged = build_preprocessed(soup, {merge()}, raw(), &report);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    std::cout << "model " << id << ": " << model.face_count() << " + " << ball.face_count() << " faces -> "
              << merged.face_count() << " faces, " << took.count() << " s\n";
    CHECK(manifold_problem(merged).empty());
    CHECK(connected_component_count(merged) == 1);
    CHECK(mesh_genus(merged) == mesh_genus(model));
    CHECK(change(report, 0, "genus_after") == change(report, 0, "genus_before"));
    CHECK(change(report, 0, "bridges") == 1);
    CHECK(change(report, 0, "unions") == 0);
    CHECK(signed_volume(merged) > signed_volume(model) + signed_volume(ball));
    // The bridge reaches max(gap, 0.02 diagonal) or the 10 nearest vertices around the gap: the
    // model's far side is untouched (same vertex count outside 0.5 of the tip, up to none lost).
    std::size_t far_before = 0, far_after = 0;
    for (const Vec3& v : model.vertices) far_before += distance(v, tip) > 0.5;
    for (const Vec3& v : merged.vertices) far_after += distance(v, tip) > 0.5;
    CHECK(far_after == far_before);
  }
}

TEST_CASE("SHREC merge-by-hull: degrade's extra shells are refused above max_gap and bridged below it") {
  const TriangleMesh model = shrec(200);  // hand, 3026 faces
  const PolygonSoup split =
      degrade(model, {{"split-components", params({{"count", std::int64_t{2}}, {"distance", 0.05}})}});
  // The widest gap a spanning tree needs: each octahedron (6 vertices) to the hand.
  const std::vector<Vec3> hand(split.vertices.begin(), split.vertices.begin() + model.vertex_count());
  double widest = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const auto first = split.vertices.begin() + static_cast<std::ptrdiff_t>(model.vertex_count() + 6 * k);
    widest = std::max(widest, min_distance(std::vector<Vec3>(first, first + 6), hand));
  }
  Vec3 lo = split.vertices.front(), hi = lo;
  for (const Vec3& p : split.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double relative = widest / distance(lo, hi);
  INFO("widest gap " << relative << " of the diagonal");
  CHECK_THROWS_WITH(preprocess(split, {merge(0.95 * relative)}),
                    Catch::Contains("above max_gap=") && Catch::Contains("use policy largest") &&
                        Catch::Contains("component 1 (3026 faces from face 0)"));
  PreprocessReport report;
  const TriangleMesh merged = build_preprocessed(split, {merge(1.05 * relative)}, raw(), &report);
  std::cout << "hand + 2 shells: " << split.faces.size() << " faces -> " << merged.face_count() << " faces\n";
  CHECK(manifold_problem(merged).empty());
  CHECK(connected_component_count(merged) == 1);
  // Bridges that long take in whole fingers: the hull can span the loop between two of them
  // and add a handle (measured: genus 2). The report must say what happened.
  CHECK(change(report, 0, "genus_before") == 0);
  CHECK(change(report, 0, "genus_after") == mesh_genus(merged));
  const bool noted = std::any_of(report.steps[0].notes.begin(), report.steps[0].notes.end(),
                                 [](const std::string& n) { return n.find("changed the genus") != std::string::npos; });
  CHECK(noted == (mesh_genus(merged) != 0));
  CHECK(change(report, 0, "bridges") == 2);
  CHECK(change(report, 0, "widest_gap_bridged") == Approx(relative).epsilon(1e-9));
}
