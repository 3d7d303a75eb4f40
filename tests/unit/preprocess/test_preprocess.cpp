// Preprocessing steps on analytic shapes: each damage made by degrade() is repaired into a valid
// closed 2-manifold with the facts the shape had (vertex count, genus, area, orientation, size
// function), and the reports count what changed.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <sfx/error.hpp>
#include <sfx/persistence/distances.hpp>
#include <sfx/preprocess/degrade.hpp>
#include <sfx/preprocess/preprocess.hpp>

#include "preprocess_checks.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {

MeshLoadOptions raw() {
  MeshLoadOptions o;
  o.normalize = false;
  return o;
}

DegradeStep damage(const std::string& name, const Params& p = {}) { return {name, p}; }

std::string failure(const PolygonSoup& soup, const std::vector<PreprocessStep>& steps) {
  try {
    build_preprocessed(soup, steps, raw());
  } catch (const MeshError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("the step registry lists every step with documented, well-formed parameters") {
  std::vector<std::string> names;
  for (const auto& info : preprocess_steps()) {
    names.push_back(info.name);
    CHECK(!info.doc.empty());
    std::set<std::string> seen;
    for (const ParamSpec& spec : info.schema) {
      INFO(info.name << "." << spec.name);
      CHECK(seen.insert(spec.name).second);
      CHECK(!spec.doc.empty());
      if (spec.type == ParamType::real || spec.type == ParamType::integer) {
        const double d = spec.type == ParamType::real ? std::get<double>(spec.default_value)
                                                      : static_cast<double>(std::get<std::int64_t>(spec.default_value));
        if (spec.min) CHECK(d >= *spec.min);
        if (spec.max) CHECK(d <= *spec.max);
      }
      if (spec.type == ParamType::choice) {
        const auto& c = spec.choices;
        CHECK(std::find(c.begin(), c.end(), std::get<std::string>(spec.default_value)) != c.end());
      }
    }
  }
  CHECK(names ==
        std::vector<std::string>{"from-points", "orient", "stitch", "fill-holes", "components", "remesh", "simplify"});
  REQUIRE(find_preprocess_step("from-soup") == find_preprocess_step("orient"));
  CHECK(find_preprocess_step("fill_holes") == nullptr);
  for (const auto& info : degrade_steps()) {
    CHECK(!info.doc.empty());
    CHECK(find_degrade_step(info.name) == &info);
  }
  CHECK(find_degrade_step("simplify")->schema.size() == find_preprocess_step("simplify")->schema.size());
}

TEST_CASE("a soup with one vertex copy per corner becomes the original mesh again (orient)") {
  const TriangleMesh sphere = icosphere(3);
  const PolygonSoup soup =
      degrade(sphere, {damage("to-soup", params({{"duplicate_fraction", 0.05}, {"seed", std::int64_t{7}}}))});
  const auto repeated = static_cast<std::size_t>(std::llround(0.05 * static_cast<double>(sphere.face_count())));
  REQUIRE(soup.vertices.size() == 3 * (sphere.face_count() + repeated));
  CHECK(validate_mesh(soup).has("boundary-edges"));

  PreprocessReport report;
  const TriangleMesh mesh = build_preprocessed(soup, {step("from-soup")}, raw(), &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh.vertex_count() == sphere.vertex_count());
  CHECK(mesh.face_count() == sphere.face_count());
  CHECK(mesh_area(mesh) == Approx(mesh_area(sphere)).epsilon(1e-12));
  CHECK(signed_volume(mesh) > 0);
  CHECK(change(report, 0, "vertices_merged") == double(soup.vertices.size() - sphere.vertex_count()));
  CHECK(change(report, 0, "duplicate_faces_removed") == static_cast<double>(repeated));
  CHECK(report.steps[0].step == "orient");
}

TEST_CASE("orient merges jittered copies within merge_tolerance and not beyond") {
  const TriangleMesh torus_mesh = torus(1.0, 0.4, 40, 20);
  // jitter 1e-8 per coordinate: copies of one vertex are at most 2 sqrt(3) 1e-8 diagonals apart.
  const PolygonSoup soup = degrade(torus_mesh, {damage("to-soup", params({{"jitter", 1e-8}}))});
  const TriangleMesh merged = build_preprocessed(soup, {step("orient", params({{"merge_tolerance", 1e-6}}))}, raw());
  CHECK(merged.vertex_count() == torus_mesh.vertex_count());
  CHECK(mesh_genus(merged) == 1);
  // Tolerance 0: only identical coordinates merge, so the jittered soup stays a soup.
  const std::string message = failure(soup, {step("orient", params({{"merge_tolerance", 0.0}}))});
  CHECK_THAT(message, Catch::Contains("boundary"));
  CHECK_THAT(message, Catch::Contains("fill-holes"));
}

TEST_CASE("flipped faces are reoriented consistently and outward, and counted") {
  const TriangleMesh sphere = icosphere(3);
  for (const double fraction : {0.1, 0.5, 0.9, 1.0}) {
    INFO("fraction " << fraction);
    const PolygonSoup soup = degrade(sphere, {damage("flip-faces", params({{"fraction", fraction}}))});
    const auto flipped = static_cast<double>(std::llround(fraction * static_cast<double>(sphere.face_count())));
    if (fraction < 1.0) CHECK(validate_mesh(soup).has("inconsistent-orientation"));
    PreprocessReport report;
    PolygonSoup repaired = preprocess(soup, {step("orient")}, &report);
    CHECK(change(report, 0, "faces_reoriented") == flipped);
    // Face by face the same triangles as the original, in the original's orientation.
    REQUIRE(repaired.faces.size() == sphere.face_count());
    for (std::size_t f = 0; f < sphere.face_count(); ++f) {
      auto a = repaired.faces[f];
      std::rotate(a.begin(), std::min_element(a.begin(), a.end()), a.end());
      std::vector<VertexId> b(sphere.triangles[f].begin(), sphere.triangles[f].end());
      std::rotate(b.begin(), std::min_element(b.begin(), b.end()), b.end());
      REQUIRE(a == b);
    }
  }
  CHECK_THAT(failure(degrade(sphere, {damage("flip-faces")}), {}),
             Catch::Contains("inconsistent-orientation: add `orient`"));
}

TEST_CASE("punched holes are filled into a closed surface of the same genus, area and size function") {
  const TriangleMesh shapes[] = {normalize_copy(icosphere(4)), normalize_copy(torus(1.0, 0.4, 96, 48)),
                                 normalize_copy(capsule(0.4, 1.2, 48, 12, 24))};
  for (const TriangleMesh& shape : shapes) {
    const int genus = mesh_genus(shape);
    for (const std::int64_t seed : {1, 2}) {
      INFO("genus " << genus << " seed " << seed);
      const PolygonSoup holed = degrade(
          shape,
          {damage("punch-holes",
                  params({{"count", std::int64_t{4}}, {"min_radius", 0.01}, {"max_radius", 0.05}, {"seed", seed}}))});
      REQUIRE(validate_mesh(holed).has("boundary-edges"));
      CHECK_THAT(failure(holed, {}), Catch::Contains("boundary-edges: add `orient`"));
      PreprocessReport report;
      const TriangleMesh filled = build_preprocessed(holed, {step("fill-holes")}, raw(), &report);
      CHECK(manifold_problem(filled).empty());
      CHECK(mesh_genus(filled) == genus);
      CHECK(change(report, 0, "holes_filled") >= 1);
      CHECK(change(report, 0, "holes_left") == 0);
      // The holes took away more than 0.5% of the area; faired patches continue the surface, so
      // the area comes back to within 0.1% (measured: within 0.002%).
      CHECK(mesh_area(triangulate(holed)) < 0.995 * mesh_area(shape));
      CHECK(mesh_area(filled) == Approx(mesh_area(shape)).epsilon(0.001));
      // The size function barely moves: f (distance from the barycenter) ranges over [0, 1] on
      // these unit-sphere meshes; the bound is 0.5% of that range (measured: at most 0.001).
      const double d =
          matching_distance(barycenter_size_function(normalize_copy(filled)), barycenter_size_function(shape));
      INFO("matching distance " << d);
      CHECK(d < 0.005);
    }
  }
}

TEST_CASE("fill-holes leaves holes above the limits open, says so, and validation names the limits") {
  const TriangleMesh sphere = normalize_copy(icosphere(4));
  const PolygonSoup holed = degrade(sphere, {damage("punch-holes", params({{"count", std::int64_t{2}}}))});
  PreprocessReport report;
  const PolygonSoup out =
      preprocess(holed, {step("fill-holes", params({{"max_hole_edges", std::int64_t{3}}}))}, &report);
  CHECK(change(report, 0, "holes_filled") == 0);
  CHECK(change(report, 0, "holes_left") == change(report, 0, "holes_found"));
  REQUIRE(!report.steps[0].notes.empty());
  CHECK_THAT(report.steps[0].notes[0], Catch::Contains("above max_hole_edges=3"));
  CHECK_THAT(failure(holed, {step("fill-holes", params({{"max_hole_diameter", 0.0}}))}),
             Catch::Contains("`fill-holes` ran but left holes open"));
}

TEST_CASE("extra shells are dropped by components: largest, and refused by components: error") {
  const TriangleMesh shape = torus(1.0, 0.3, 48, 24);
  const PolygonSoup split = degrade(shape, {damage("split-components", params({{"count", std::int64_t{3}}}))});
  CHECK(validate_mesh(split).has("components"));
  CHECK_THAT(failure(split, {}), Catch::Contains("components: add `components`"));
  PreprocessReport report;
  const TriangleMesh kept = build_preprocessed(split, {step("components")}, raw(), &report);
  CHECK(kept.vertex_count() == shape.vertex_count());
  CHECK(kept.face_count() == shape.face_count());
  CHECK(mesh_genus(kept) == 1);
  CHECK(change(report, 0, "components_dropped") == 3);
  // By face count the octahedra (8 faces) are small too; both measures agree here.
  CHECK(build_preprocessed(split, {step("components", params({{"by", std::string("faces")}}))}, raw()).face_count() ==
        shape.face_count());
  CHECK_THROWS_WITH(build_preprocessed(split, {step("components", params({{"policy", std::string("error")}}))}, raw()),
                    Catch::Contains("4 connected components") && Catch::Contains("policy largest"));
}

TEST_CASE("stitch closes a seam whose vertices were duplicated") {
  const TriangleMesh sphere = icosphere(3);
  // Upper faces (centroid z > 0) get their own copies of their vertices: an open seam at the equator.
  PolygonSoup soup;
  std::vector<int> lower(sphere.vertex_count(), -1), upper(sphere.vertex_count(), -1);
  for (const Triangle& t : sphere.triangles) {
    const bool up = sphere.vertices[t[0]].z + sphere.vertices[t[1]].z + sphere.vertices[t[2]].z > 0;
    std::vector<int>& map = up ? upper : lower;
    std::vector<VertexId> face;
    for (VertexId v : t) {
      if (map[v] < 0) {
        map[v] = static_cast<int>(soup.vertices.size());
        soup.vertices.push_back(sphere.vertices[v]);
      }
      face.push_back(static_cast<VertexId>(map[v]));
    }
    soup.faces.push_back(face);
  }
  REQUIRE(soup.vertices.size() > sphere.vertex_count());
  PreprocessReport report;
  const TriangleMesh mesh = build_preprocessed(soup, {step("stitch")}, raw(), &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh.vertex_count() == sphere.vertex_count());
  CHECK(change(report, 0, "edges_stitched") == change(report, 0, "boundary_edges_before") / 2);
  CHECK(change(report, 0, "boundary_edges_after") == 0);
}

TEST_CASE("simplify keeps the requested fraction of the vertices and the topology") {
  const TriangleMesh shape = torus(1.0, 0.4, 80, 40);  // 3200 vertices
  PreprocessReport report;
  const TriangleMesh simple = build_preprocessed(soup_of(shape), {step("simplify")}, raw(), &report);
  CHECK(manifold_problem(simple).empty());
  CHECK(mesh_genus(simple) == 1);
  CHECK(static_cast<double>(simple.vertex_count()) == Approx(320).margin(3));
  // Vertices stay on the torus |(sqrt(x^2 + y^2) - 1, z)| = 0.4 up to the quadric error.
  for (const Vec3& p : simple.vertices)
    REQUIRE(std::hypot(std::hypot(p.x, p.y) - 1.0, p.z) == Approx(0.4).margin(0.02));
  const TriangleMesh budget =
      build_preprocessed(soup_of(shape), {step("simplify", params({{"target_faces", std::int64_t{1000}}}))}, raw());
  CHECK(static_cast<double>(budget.face_count()) == Approx(1000).margin(2));
}

TEST_CASE("remesh reaches a target face count and stays on the surface") {
  const TriangleMesh sphere = icosphere(4);  // 5120 faces
  PreprocessReport report;
  const TriangleMesh mesh = build_preprocessed(
      soup_of(sphere), {step("remesh", params({{"target_faces", std::int64_t{1500}}}))}, raw(), &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh_genus(mesh) == 0);
  CHECK(static_cast<double>(mesh.face_count()) == Approx(1500).epsilon(0.3));
  for (const Vec3& p : mesh.vertices) REQUIRE(norm(p) == Approx(1.0).margin(0.01));
}

TEST_CASE("remesh refuses an edge length that would make more than 10 million faces, before any work") {
  // 1e-9 of the diagonal once ran CGAL out of 24 GB.
  const TriangleMesh sphere = icosphere(2);
  CHECK_THROWS_WITH(
      build_preprocessed(soup_of(sphere), {step("remesh", params({{"target_edge_length", 1e-9}}))}, raw(), nullptr),
      Catch::Contains("faces, more than the 10000000 allowed; choose a longer target_edge_length"));
  CHECK_THROWS_AS(
      build_preprocessed(soup_of(sphere), {step("remesh", params({{"target_edge_length", 1e-9}}))}, raw(), nullptr),
      sfx::ConfigError);
  // Near the limit: area / (sqrt(3)/4 L^2) faces; area ~4 pi, diagonal 2 sqrt(3), so 2e-4 of the
  // diagonal (L ~ 6.9e-4) gives ~6e7 faces.
  CHECK_THROWS_AS(
      build_preprocessed(soup_of(sphere), {step("remesh", params({{"target_edge_length", 2e-4}}))}, raw(), nullptr),
      sfx::ConfigError);
}

TEST_CASE("a point cloud sampled from a surface is reconstructed into a closed surface near it") {
  const TriangleMesh sphere = normalize_copy(icosphere(4));
  const PolygonSoup cloud = degrade(sphere, {damage("sample-points", params({{"count", std::int64_t{5000}}}))});
  REQUIRE(cloud.faces.empty());
  REQUIRE(cloud.normals.size() == 5000);
  for (std::size_t i = 0; i < cloud.vertices.size(); ++i) {
    REQUIRE(norm(cloud.normals[i]) == Approx(1.0));
    REQUIRE(dot(cloud.normals[i], cloud.vertices[i]) > 0.95);  // outward on a sphere
  }
  CHECK_THAT(failure(cloud, {}), Catch::Contains("add `from-points`"));
  CHECK_THROWS_WITH(preprocess(cloud, {step("orient")}), Catch::Contains("put `from-points` before this step"));
  PreprocessReport report;
  const TriangleMesh mesh = build_preprocessed(cloud, {step("from-points")}, raw(), &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh_genus(mesh) == 0);
  // Both ways: reconstructed vertices within 2% of the radius from the sphere, and every sphere
  // vertex within 0.05 of a dense sample of the reconstruction (its spacing is about 0.025).
  for (const Vec3& p : mesh.vertices) REQUIRE(norm(p) == Approx(1.0).margin(0.02));
  const PolygonSoup dense = degrade(mesh, {damage("sample-points", params({{"count", std::int64_t{20000}}}))});
  CHECK(directed_hausdorff(sphere.vertices, dense.vertices) < 0.05);
  CHECK(change(report, 0, "points") == 5000);
  // Reproducible: the same cloud gives the same surface, vertex for vertex.
  const TriangleMesh again = build_preprocessed(cloud, {step("from-points")}, raw());
  REQUIRE(again.vertex_count() == mesh.vertex_count());
  CHECK(again.vertices == mesh.vertices);
}

TEST_CASE("bad inputs give errors naming the source and the step") {
  PolygonSoup soup = soup_of(icosphere(1));
  soup.source = "broken.off";
  soup.faces[3][1] = 999;
  CHECK_THROWS_WITH(preprocess(soup, {step("orient")}),
                    Catch::Contains("broken.off: preprocess step 'orient': face 3") && Catch::Contains("999"));
  CHECK_THROWS_WITH(preprocess(soup, {step("warp")}), Catch::Contains("'warp': unknown step"));
  soup = soup_of(icosphere(1));
  soup.vertices[2].y = std::nan("");
  CHECK_THROWS_WITH(preprocess(soup, {step("fill-holes")}), Catch::Contains("vertex 2 has a non-finite coordinate"));
  CHECK_THROWS_AS(preprocess(soup_of(icosphere(1)), {step("orient", params({{"tolerance", 0.1}}))}), ConfigError);
  // A non-manifold soup is refused by the halfedge-based steps with the step that fixes it.
  PolygonSoup flipped = degrade(icosphere(2), {damage("flip-faces")});
  CHECK_THROWS_WITH(preprocess(flipped, {step("fill-holes")}), Catch::Contains("put `orient` before this step"));
  CHECK_NOTHROW(build_preprocessed(flipped, {step("orient"), step("fill-holes")}, raw()));
}

TEST_CASE("orient cuts a non-manifold edge into borders that the later steps repair") {
  const TriangleMesh sphere = icosphere(2);
  PolygonSoup soup = soup_of(sphere);
  // A fin: a third face on the edge of face 0, pointing out of the sphere.
  const Triangle t = sphere.triangles[0];
  const Vec3 mid = (sphere.vertices[t[0]] + sphere.vertices[t[1]]) * 0.5;
  soup.vertices.push_back(mid * 1.5);
  soup.faces.push_back({t[0], t[1], static_cast<VertexId>(soup.vertices.size() - 1)});
  CHECK(validate_mesh(soup).has("non-manifold-edges"));
  CHECK_THAT(failure(soup, {}), Catch::Contains("non-manifold-edges: add `orient`"));
  PreprocessReport report;
  const TriangleMesh mesh = build_preprocessed(
      soup, {step("orient"), step("stitch"), step("fill-holes"), step("components")}, raw(), &report);
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh_genus(mesh) == 0);
  CHECK(change(report, 0, "vertices_duplicated") >= 2);
  CHECK(mesh_area(mesh) == Approx(mesh_area(sphere)).epsilon(0.01));
}

TEST_CASE("from-points refuses clouds it cannot reconstruct, with the point") {
  PolygonSoup cloud = degrade(icosphere(2), {damage("sample-points", params({{"count", std::int64_t{100}}}))});
  cloud.source = "cloud.xyz";
  PolygonSoup zero = cloud;
  zero.normals[17] = {0, 0, 0};
  CHECK_THROWS_WITH(preprocess(zero, {step("from-points")}),
                    Catch::Contains("cloud.xyz: preprocess step 'from-points': point 17 has a zero normal"));
  PolygonSoup few = cloud;
  few.vertices.resize(5);
  few.normals.resize(5);
  CHECK_THROWS_WITH(preprocess(few, {step("from-points")}), Catch::Contains("only 5 points"));
  PolygonSoup no_normals = cloud;
  no_normals.normals.clear();
  CHECK_THROWS_WITH(preprocess(no_normals, {step("from-points")}), Catch::Contains("one normal per point"));
  CHECK_THROWS_WITH(degrade(icosphere(1), {damage("sample-points"), damage("flip-faces")}),
                    Catch::Contains("sample-points must be the last step"));
}
