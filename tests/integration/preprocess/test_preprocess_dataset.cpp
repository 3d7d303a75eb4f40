// Preprocessing on real broken inputs made from SHREC 2007 Watertight meshes: each damage is
// repaired into a valid closed 2-manifold with the original's facts (genus, vertex count, area),
// and the size function of the repaired mesh stays close to the original's.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <sfx/persistence/distances.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "support/shapes.hpp"
#include "unit/preprocess/preprocess_checks.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {

TriangleMesh shrec(int id) {
  TriangleMesh mesh = load_mesh(std::string(SFX_DATASET_DIR) + "/meshes/" + std::to_string(id) + ".off.gz");
  return mesh;
}

// Normalized like every model in the pipeline (the size functions are compared in those units).
TriangleMesh build(const PolygonSoup& soup, const std::vector<PreprocessStep>& steps,
                   PreprocessReport* report = nullptr) {
  return build_preprocessed(soup, steps, {}, report);
}

double sf_distance(const TriangleMesh& a, const TriangleMesh& b) {
  return matching_distance(barycenter_size_function(a), barycenter_size_function(b));
}

// human (genus 0, 20096 faces), cup (genus 1), octopus (2682 faces), chair (genus 3)
constexpr int kModels[] = {2, 34, 125, 105};

}  // namespace

TEST_CASE("SHREC: punched holes are filled, and genus, area and size function come back") {
  for (const int id : kModels) {
    const TriangleMesh original = shrec(id);
    const PolygonSoup holed = degrade(original, {{"punch-holes", params({{"count", std::int64_t{5}},
                                                                         {"min_radius", 0.004},
                                                                         {"max_radius", 0.015},
                                                                         {"seed", std::int64_t{id}}})}});
    INFO("model " << id << ": " << original.face_count() - holed.faces.size() << " faces removed");
    REQUIRE(validate_mesh(holed).has("boundary-edges"));
    PreprocessReport report;
    const TriangleMesh filled = build(holed, {step("fill-holes")}, &report);
    CHECK(manifold_problem(filled).empty());
    CHECK(mesh_genus(filled) == mesh_genus(original));
    CHECK(change(report, 0, "holes_left") == 0);
    CHECK(mesh_area(filled) == Approx(mesh_area(original)).epsilon(0.005));
    const double d = sf_distance(filled, original);
    INFO("matching distance " << d);
    CHECK(d < 0.03);
  }
}

TEST_CASE("SHREC: soups, flipped faces and extra shells are repaired to the original mesh") {
  for (const int id : kModels) {
    INFO("model " << id);
    const TriangleMesh original = shrec(id);
    const TriangleMesh soup_fixed =
        build(degrade(original, {{"to-soup", params({{"duplicate_fraction", 0.02}})}}), {step("from-soup")});
    CHECK(soup_fixed.vertex_count() == original.vertex_count());
    CHECK(soup_fixed.face_count() == original.face_count());
    CHECK(mesh_area(soup_fixed) == Approx(mesh_area(original)).epsilon(1e-9));

    PreprocessReport report;
    const TriangleMesh flip_fixed =
        build(degrade(original, {{"flip-faces", params({{"fraction", 0.3}})}}), {step("orient")}, &report);
    CHECK(manifold_problem(flip_fixed).empty());
    CHECK(signed_volume(flip_fixed) > 0);
    CHECK(change(report, 0, "faces_reoriented") == std::round(0.3 * static_cast<double>(original.face_count())));

    const TriangleMesh kept =
        build(degrade(original, {{"split-components", params({{"count", std::int64_t{2}}})}}), {step("components")});
    CHECK(kept.face_count() == original.face_count());
    CHECK(sf_distance(kept, original) < 1e-9);

    // All at once, in the documented order.
    const PolygonSoup wrecked =
        degrade(original, {{"punch-holes", params({{"count", std::int64_t{3}}, {"max_radius", 0.01}})},
                           {"split-components", {}},
                           {"flip-faces", {}},
                           {"to-soup", {}}});
    const TriangleMesh all = build(wrecked, {step("orient"), step("fill-holes"), step("components")});
    CHECK(manifold_problem(all).empty());
    CHECK(mesh_genus(all) == mesh_genus(original));
    CHECK(sf_distance(all, original) < 0.03);
  }
}

TEST_CASE("SHREC: a sampled point cloud is reconstructed into a closed surface near the original") {
  for (const int id : {2, 161}) {  // human, teddy
    INFO("model " << id);
    const TriangleMesh original = shrec(id);
    const PolygonSoup cloud = degrade(original, {{"sample-points", params({{"count", std::int64_t{30000}}})}});
    PreprocessReport report;
    MeshLoadOptions same_frame;
    same_frame.normalize = false;
    const TriangleMesh mesh = build_preprocessed(cloud, {step("from-points")}, same_frame, &report);
    CHECK(manifold_problem(mesh).empty());
    // Both normalized by the same similarity (the original's), distances in its unit sphere.
    const double to_original = directed_hausdorff(mesh.vertices, original.vertices, 7);
    // Original vertices against a dense sample of the reconstruction (not its coarser vertices).
    const PolygonSoup dense = degrade(mesh, {{"sample-points", params({{"count", std::int64_t{60000}}})}});
    const double from_original = directed_hausdorff(original.vertices, dense.vertices, 7);
    INFO("Hausdorff reconstruction->original " << to_original << ", original->reconstruction " << from_original);
    CHECK(to_original < 0.03);
    CHECK(from_original < 0.05);
  }
}

TEST_CASE("SHREC: the paper's robustness test, a model against its 10%-vertex simplification") {
  std::vector<TriangleMesh> originals;
  std::vector<SizeFunction> functions;
  for (const int id : kModels) {
    originals.push_back(shrec(id));
    functions.push_back(barycenter_size_function(originals.back()));
  }
  for (std::size_t i = 0; i < originals.size(); ++i) {
    INFO("model " << kModels[i]);
    const TriangleMesh& original = originals[i];
    const TriangleMesh simple = build(degrade(original, {{"simplify", {}}}), {});
    CHECK(manifold_problem(simple).empty());
    CHECK(mesh_genus(simple) == mesh_genus(original));
    CHECK(static_cast<double>(simple.vertex_count()) ==
          Approx(0.1 * static_cast<double>(original.vertex_count())).epsilon(0.02));
    // Region values move by up to a level interval (1/16 of f's range [0, 1] with 15 levels)
    // when a contour crosses a level differently; the bound is two intervals. And as in the
    // paper, the simplified model is not farther from its original than any other model is (chair
    // 105 ties: both distances are the cost of sending the same cornerpoint of the original,
    // (0.057, 0.248), to the diagonal).
    const double d = matching_distance(barycenter_size_function(simple), functions[i]);
    double nearest_other = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < originals.size(); ++j)
      if (j != i) nearest_other = std::min(nearest_other, matching_distance(functions[i], functions[j]));
    INFO("matching distance " << d << ", nearest other model " << nearest_other);
    CHECK(d < 0.125);
    CHECK(d <= nearest_other);
  }
}

TEST_CASE("SHREC: per-step timings on a 20k-face mesh", "[.timing]") {
  const TriangleMesh original = shrec(2);
  auto run = [&](const char* label, const PolygonSoup& soup, const std::vector<PreprocessStep>& steps) {
    PreprocessReport report;
    const auto start = std::chrono::steady_clock::now();
    const TriangleMesh mesh = build_preprocessed(soup, steps, {}, &report);
    const std::chrono::duration<double> total = std::chrono::steady_clock::now() - start;
    std::cout << label << ": " << soup.faces.size() << " faces in, " << mesh.face_count() << " out, total "
              << total.count() << " s;";
    for (const StepReport& s : report.steps) std::cout << ' ' << s.step << ' ' << s.changes.at("seconds") << " s";
    std::cout << '\n';
  };
  run("orient (soup)", degrade(original, {{"to-soup", {}}}), {step("orient")});
  run("stitch (soup)", degrade(original, {{"to-soup", {}}}), {step("stitch")});
  run("fill-holes (5 holes)", degrade(original, {{"punch-holes", params({{"count", std::int64_t{5}}})}}),
      {step("fill-holes")});
  run("components (+2 shells)", degrade(original, {{"split-components", params({{"count", std::int64_t{2}}})}}),
      {step("components")});
  run("remesh (20k faces)", soup_of(original), {step("remesh", params({{"target_faces", std::int64_t{20000}}}))});
  run("simplify (10%)", soup_of(original), {step("simplify")});
  run("from-points (30k points)", degrade(original, {{"sample-points", params({{"count", std::int64_t{30000}}})}}),
      {step("from-points")});
  SUCCEED();
}
