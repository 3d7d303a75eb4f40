// components: {policy: merge-by-hull} on analytic shapes: overlapping spheres give their union
// (lens formula), an inner shell is dropped, a torus keeps or loses its handle as a boolean union
// must, disjoint spheres are bridged into one solid whose volume is bounded by the bridge's
// reach, and bad inputs (far apart, open, self-intersecting, out-of-range parameters) are
// refused by name.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <sfx/error.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <tuple>

#include "preprocess_checks.hpp"
#include "support/shapes.hpp"

using namespace sfx;
using namespace sfx::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

MeshLoadOptions raw() {
  MeshLoadOptions o;
  o.normalize = false;
  return o;
}

TriangleMesh moved(const TriangleMesh& mesh, const Vec3& offset) {
  Similarity s;
  s.translation = offset;
  return transformed(mesh, s);
}

// The meshes as one soup, each a connected component of it, in the order given.
PolygonSoup joined(const std::vector<TriangleMesh>& meshes) {
  PolygonSoup soup;
  soup.source = "joined.off";
  for (const TriangleMesh& mesh : meshes) {
    const auto base = static_cast<VertexId>(soup.vertices.size());
    soup.vertices.insert(soup.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const Triangle& t : mesh.triangles) soup.faces.push_back({base + t[0], base + t[1], base + t[2]});
  }
  return soup;
}

PreprocessStep merge(Params extra = {}) {
  extra.set("policy", std::string("merge-by-hull"));
  return step("components", extra);
}

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Volume of the intersection (lens) of two balls of radius r whose centres are d < 2r apart.
double lens_volume(double r, double d) { return kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0; }

std::set<std::tuple<double, double, double>> point_set(const std::vector<Vec3>& points) {
  std::set<std::tuple<double, double, double>> out;
  for (const Vec3& p : points) out.insert({p.x, p.y, p.z});
  return out;
}

bool noted(const PreprocessReport& report, const std::string& text) {
  for (const std::string& note : report.steps.at(0).notes)
    if (note.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("merge-by-hull: two overlapping spheres become their union (lens formula)") {
  const double r = 1.0, d = 1.0;
  const TriangleMesh a = icosphere(4, r);
  const TriangleMesh b = moved(icosphere(4, r), {d, 0, 0});
  PreprocessReport report;
  const TriangleMesh u = build_preprocessed(joined({a, b}), {merge()}, raw(), &report);
  CHECK(manifold_problem(u).empty());
  CHECK(connected_component_count(u) == 1);
  CHECK(mesh_genus(u) == 0);
  CHECK(change(report, 0, "components_found") == 2);
  CHECK(change(report, 0, "unions") == 1);
  CHECK(change(report, 0, "bridges") == 0);
  CHECK(change(report, 0, "shells_dropped") == 0);
  CHECK(noted(report, "united component 1"));
  // Analytic union 2 V - lens = 7.0686. icosphere(4) encloses 0.22% less than its sphere and
  // the union comes out 0.19% below (measured); 1% bounds discretization plus boolean error.
  const double analytic = 2 * sphere_volume(r) - lens_volume(r, d);
  INFO("volume " << signed_volume(u) << ", analytic " << analytic << ", one mesh sphere " << signed_volume(a));
  CHECK(signed_volume(u) == Approx(analytic).epsilon(0.01));
  // Every vertex is on the union's boundary: on one sphere's mesh, and not inside the other
  // sphere by more than the mesh's chord depth (icosphere(4): face centroids at most 0.0012 deep, measured).
  for (const Vec3& p : u.vertices) {
    const double da = norm(p) - r, db = norm(p - Vec3{d, 0, 0}) - r;
    REQUIRE(std::min(da, db) <= 1e-9);
    REQUIRE(std::min(da, db) >= -0.002);
    REQUIRE(std::max(da, db) >= -0.002);
  }
}

TEST_CASE("merge-by-hull: a shell inside another is dropped, the outer one kept as it is") {
  const TriangleMesh outer = icosphere(4);
  const TriangleMesh inner = moved(icosphere(2, 0.3), {0.2, 0.1, 0});
  for (const bool cavity : {false, true}) {
    INFO("inner shell " << (cavity ? "oriented inward (a cavity)" : "oriented outward"));
    PolygonSoup soup = joined({inner, outer});  // the inner one first: it is component 1
    if (cavity)
      for (std::size_t f = 0; f < inner.face_count(); ++f) std::reverse(soup.faces[f].begin(), soup.faces[f].end());
    PreprocessReport report;
    const TriangleMesh kept = build_preprocessed(soup, {merge()}, raw(), &report);
    CHECK(change(report, 0, "shells_dropped") == 1);
    CHECK(change(report, 0, "faces_dropped") == inner.face_count());
    CHECK(change(report, 0, "unions") == 0);
    CHECK(change(report, 0, "bridges") == 0);
    CHECK(kept.face_count() == outer.face_count());
    CHECK(point_set(kept.vertices) == point_set(outer.vertices));
    CHECK(noted(report, "dropped component 1"));
    CHECK(noted(report, "inside component 2"));
    CHECK(noted(report, "cavity") == cavity);
  }
}

TEST_CASE("merge-by-hull: a torus united with a sphere keeps its handle, or loses it when the sphere fills it") {
  const TriangleMesh ring = torus(1.0, 0.4, 64, 32);  // hole radius 0.6
  {
    // A sphere through the tube: the hole stays open, genus 1 (Euler characteristic 0).
    PreprocessReport report;
    const TriangleMesh u =
        build_preprocessed(joined({ring, moved(icosphere(3, 0.6), {1, 0, 0})}), {merge()}, raw(), &report);
    CHECK(manifold_problem(u).empty());
    CHECK(connected_component_count(u) == 1);
    CHECK(euler_characteristic(u) == 0);
    CHECK(change(report, 0, "unions") == 1);
    CHECK(signed_volume(u) > signed_volume(ring));
  }
  {
    // A sphere at the centre reaching into the tube: it plugs the hole, genus 0.
    PreprocessReport report;
    const TriangleMesh u = build_preprocessed(joined({ring, icosphere(3, 0.75)}), {merge()}, raw(), &report);
    CHECK(manifold_problem(u).empty());
    CHECK(euler_characteristic(u) == 2);
    CHECK(change(report, 0, "genus_before") == 1);
    CHECK(change(report, 0, "genus_after") == 0);
  }
}

TEST_CASE("merge-by-hull: disjoint spheres are bridged into one solid, untouched away from the bridge") {
  const double gap = 0.1;
  const TriangleMesh a = icosphere(3);
  const TriangleMesh b = moved(icosphere(3), {2 + gap, 0, 0});  // (1,0,0) and (1.1,0,0) are vertices
  const PolygonSoup soup = joined({a, b});
  PreprocessReport report;
  const TriangleMesh u = build_preprocessed(soup, {merge()}, raw(), &report);
  CHECK(manifold_problem(u).empty());
  CHECK(connected_component_count(u) == 1);
  CHECK(mesh_genus(u) == 0);
  CHECK(change(report, 0, "bridges") == 1);
  CHECK(change(report, 0, "unions") == 0);
  const double diagonal = std::sqrt((4 + gap) * (4 + gap) + 8);
  CHECK(change(report, 0, "widest_gap_bridged") == Approx(gap / diagonal).epsilon(1e-9));
  CHECK(noted(report, "bridged component 1"));

  // The bridge uses the vertices within max(gap, 0.02 diagonal) of the gap's end points, or the
  // 10 nearest: they all lie within reach R of them, so the hull lies in the capsule of radius R
  // around the gap segment.
  const Vec3 p{1, 0, 0};
  std::vector<double> dist;
  for (const Vec3& v : a.vertices) dist.push_back(distance(v, p));
  std::sort(dist.begin(), dist.end());
  const double reach = std::max({gap, 0.02 * diagonal, dist[9]});
  const double sum = signed_volume(a) + signed_volume(b);
  const double bound = sum + kPi * reach * reach * gap + sphere_volume(reach);
  INFO("volume " << signed_volume(u) << ", spheres " << sum << ", bound " << bound << ", reach " << reach);
  CHECK(signed_volume(u) > sum);
  CHECK(signed_volume(u) <= bound);
  // Vertices out of reach of the bridge are all still there, exactly.
  const auto out = point_set(u.vertices);
  for (const Vec3& v : soup.vertices)
    if (distance(v, p) > 2 * reach && distance(v, Vec3{1 + gap, 0, 0}) > 2 * reach) REQUIRE(out.count({v.x, v.y, v.z}));
}

TEST_CASE("merge-by-hull with bridge tube: a connected sum through the nearest triangles, genus added") {
  const double gap = 0.1;
  const TriangleMesh a = icosphere(3);
  const TriangleMesh b = moved(icosphere(3), {2 + gap, 0, 0});
  Params tube;
  tube.set("bridge", std::string("tube"));
  PreprocessReport report;
  const TriangleMesh u = build_preprocessed(joined({a, b}), {merge(tube)}, raw(), &report);
  CHECK(manifold_problem(u).empty());
  CHECK(connected_component_count(u) == 1);
  CHECK(mesh_genus(u) == 0);
  CHECK(change(report, 0, "bridges") == 1);
  CHECK(change(report, 0, "tubes") == 1);
  // Two faces removed, six added; no vertex added or moved.
  CHECK(u.face_count() == a.face_count() + b.face_count() + 4);
  CHECK(point_set(u.vertices) == point_set(joined({a, b}).vertices));
  // The tube is thin: the volume grows by less than a prism over one triangle along the gap.
  const double sum = signed_volume(a) + signed_volume(b);
  CHECK(signed_volume(u) == Approx(sum).epsilon(1e-3));
  CHECK(noted(report, "by a tube"));

  // A torus beside a sphere: genus 1 + 0 = 1 (a hull may fill or add handles, a tube never does).
  const TriangleMesh ring = moved(torus(1.0, 0.3, 48, 16), {0, 0, 1.5});  // gap ~0.5, 0.11 of the diagonal
  tube.set("max_gap", 0.5);
  PreprocessReport ring_report;
  const TriangleMesh v = build_preprocessed(joined({icosphere(3), ring}), {merge(tube)}, raw(), &ring_report);
  CHECK(manifold_problem(v).empty());
  CHECK(connected_component_count(v) == 1);
  CHECK(mesh_genus(v) == 1);
}

TEST_CASE("merge-by-hull: a chain of spheres out of index order is bridged along its spanning tree") {
  // Components 1, 2, 3 at x = 0, 4.25, 2.1: the tree's edges are 1-3 (gap 0.1), then 3-2 (gap
  // 0.15); 1-2 (gap 2.25) is not used.
  const PolygonSoup soup = joined({icosphere(3), moved(icosphere(3), {4.25, 0, 0}), moved(icosphere(3), {2.1, 0, 0})});
  PreprocessReport report;
  const TriangleMesh u = build_preprocessed(soup, {merge()}, raw(), &report);
  CHECK(manifold_problem(u).empty());
  CHECK(connected_component_count(u) == 1);
  CHECK(mesh_genus(u) == 0);
  CHECK(change(report, 0, "bridges") == 2);
  const double diagonal = std::sqrt(6.25 * 6.25 + 8);
  CHECK(change(report, 0, "widest_gap_bridged") == Approx(0.15 / diagonal).epsilon(1e-9));
  CHECK(noted(report, "bridged component 1 (1280 faces from face 0) and component 3"));
  CHECK(noted(report, "bridged component 2 (1280 faces from face 1280) and component 3"));
  // The outer spheres' far sides are untouched.
  for (const Vec3 far : {Vec3{-1, 0, 0}, Vec3{5.25, 0, 0}})
    CHECK(std::any_of(u.vertices.begin(), u.vertices.end(), [&](const Vec3& v) { return distance(v, far) < 1e-12; }));
}

TEST_CASE("merge-by-hull: all three stages at once, and the same input gives the same surface") {
  // Big sphere; a sphere overlapping it; a small shell inside it; a sphere a small gap away.
  const PolygonSoup soup = joined({icosphere(3), moved(icosphere(3, 0.6), {0.9, 0.3, 0}),
                                   moved(icosphere(1, 0.2), {-0.3, 0, 0.2}), moved(icosphere(3, 0.5), {0, 0, 1.6})});
  PreprocessReport report;
  const PolygonSoup once = preprocess(soup, {merge()}, &report);
  CHECK(change(report, 0, "components_found") == 4);
  CHECK(change(report, 0, "shells_dropped") == 1);
  CHECK(change(report, 0, "unions") == 1);
  CHECK(change(report, 0, "bridges") == 1);
  const TriangleMesh mesh = build_mesh(once, raw());
  CHECK(manifold_problem(mesh).empty());
  CHECK(mesh_genus(mesh) == 0);
  const PolygonSoup twice = preprocess(soup, {merge()});
  CHECK(twice.vertices == once.vertices);
  CHECK(twice.faces == once.faces);
}

TEST_CASE("merge-by-hull: far-apart, open or self-intersecting components and bad parameters are refused by name") {
  const TriangleMesh a = icosphere(2);
  const TriangleMesh far = moved(icosphere(2), {5, 0, 0});  // gap 3 = 0.40 of the diagonal
  CHECK_THROWS_WITH(preprocess(joined({a, far}), {merge()}),
                    Catch::Contains("joined.off: preprocess step 'components': component 1 (320 faces from face 0) "
                                    "and component 2 (320 faces from face 320)") &&
                        Catch::Contains("above max_gap=0.1") && Catch::Contains("use policy largest"));
  CHECK_NOTHROW(build_preprocessed(joined({a, far}), {merge(params({{"max_gap", 0.5}}))}, raw()));

  PolygonSoup open = joined({a, moved(icosphere(2), {1, 0, 0})});
  open.faces.pop_back();
  CHECK_THROWS_WITH(preprocess(open, {merge()}), Catch::Contains("component 2 (319 faces from face 320) is not "
                                                                 "closed (3 boundary edges)") &&
                                                     Catch::Contains("run fill-holes before components"));

  // Spheres touching at one point, (1, 0, 0): a union, but pinched, not one 2-manifold.
  CHECK_THROWS_WITH(preprocess(joined({a, moved(icosphere(2), {2, 0, 0})}), {merge()}),
                    Catch::Contains("the surfaces of component 1 (320 faces from face 0) and component 2 (320 faces "
                                    "from face 320) only touch"));

  // The vertex at +x pulled through the sphere to (-1.3, 0, 0): its fan of faces crosses the
  // far side, where a small sphere meets it.
  TriangleMesh spiked = icosphere(2);
  for (Vec3& v : spiked.vertices)
    if (v.x > 0.999) v = {-1.3, 0, 0};
  CHECK_THROWS_WITH(preprocess(joined({moved(icosphere(2, 0.3), {-1.0, 0.05, 0.02}), spiked}), {merge()}),
                    Catch::Contains("cannot unite component 1 (320 faces from face 0) and component 2 (320 faces "
                                    "from face 320): component 2 (320 faces from face 320) intersects itself") &&
                        Catch::Contains("use policy largest"));

  CHECK_THROWS_WITH(preprocess(joined({a, far}), {merge(params({{"bridge_radius", 2.0}}))}),
                    Catch::Contains("parameter 'bridge_radius' = 2") && Catch::Contains("outside [0, 1]"));
  CHECK_THROWS_AS(preprocess(joined({a, far}), {merge(params({{"max_gap", -0.1}}))}), ConfigError);
  CHECK_THROWS_WITH(preprocess(joined({a, far}), {step("components", params({{"policy", std::string("merge")}}))}),
                    Catch::Contains("expected one of largest, merge-by-hull, error"));
}
