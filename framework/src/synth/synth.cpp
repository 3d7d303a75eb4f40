// Synthetic dataset: meshing with face-count and topology control, placement, files.
#include <sfx/synth/synth.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

#include "synth/implicit.hpp"
#include "synth/random.hpp"
#include "synth/shapes.hpp"
#include "synth/surface_mesher.hpp"

namespace sfx {
namespace {

namespace fs = std::filesystem;
using synth::Field;
using synth::Random;

constexpr std::size_t kMinFaces = 1000;
constexpr std::size_t kMaxFaces = 1000000;
// CGAL Mesh_3's facet refinement with size bound r gives about area / (kAreaPerFace * r^2) faces
// (measured on these classes: the 36 demo models average 4000 faces for a 4000 target); only the
// first attempt relies on it, later ones correct from the count.
constexpr double kAreaPerFace = 0.95;
constexpr double kDistanceRatio = 0.3;  // distance bound / radius bound
// Distance bound / feature radius: a tube of radius rho then gets edges of about
// sqrt(8 rho d) ~ 1.4 rho however coarse the target, so thin handles and rims stay open.
constexpr double kFeatureDistance = 0.25;
// Radius bound / feature radius at most: coarser meshes lose thin parts or the whole surface
// (too few seeds), so small targets are exceeded rather than met with a wrong shape.
constexpr double kMaxRadiusPerFeature = 1.5;
constexpr double kFaceTolerance = 1.4;  // accepted: target / 1.4 .. target * 1.4
constexpr int kMaxAttempts = 7;

std::string seed_text(std::uint64_t seed) { return std::to_string(seed); }

// Makes the triangles of a closed surface agree in orientation (breadth-first across shared
// edges), then points them outward (positive enclosed volume). Edges with other than two faces are
// left as they are: validation reports them.
void orient(TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  struct Side {
    std::uint64_t key;
    std::uint32_t face;
  };
  std::vector<Side> sides;
  sides.reserve(3 * n);
  auto key = [](VertexId a, VertexId b) { return static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b); };
  for (std::size_t f = 0; f < n; ++f)
    for (int i = 0; i < 3; ++i)
      sides.push_back({key(mesh.triangles[f][i], mesh.triangles[f][(i + 1) % 3]), static_cast<std::uint32_t>(f)});
  std::sort(sides.begin(), sides.end(),
            [](const Side& x, const Side& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  auto neighbour = [&](std::uint32_t f, VertexId a, VertexId b) -> std::int64_t {
    const std::uint64_t k = key(a, b);
    auto it = std::lower_bound(sides.begin(), sides.end(), k, [](const Side& s, std::uint64_t v) { return s.key < v; });
    if (it == sides.end() || it->key != k || it + 1 == sides.end() || (it + 1)->key != k) return -1;
    if (it + 2 != sides.end() && (it + 2)->key == k) return -1;  // non-manifold
    return it->face == f ? (it + 1)->face : it->face;
  };
  auto has_directed = [&](const Triangle& t, VertexId a, VertexId b) {
    for (int i = 0; i < 3; ++i)
      if (t[i] == a && t[(i + 1) % 3] == b) return true;
    return false;
  };
  std::vector<char> done(n, 0);
  std::vector<std::uint32_t> queue;
  for (std::size_t start = 0; start < n; ++start) {
    if (done[start]) continue;
    done[start] = 1;
    queue.assign(1, static_cast<std::uint32_t>(start));
    while (!queue.empty()) {
      const std::uint32_t f = queue.back();
      queue.pop_back();
      const Triangle t = mesh.triangles[f];
      for (int i = 0; i < 3; ++i) {
        const VertexId a = t[i], b = t[(i + 1) % 3];
        const std::int64_t g = neighbour(f, a, b);
        if (g < 0 || done[g]) continue;
        // A consistent neighbour runs the shared edge the other way.
        if (has_directed(mesh.triangles[g], a, b)) std::swap(mesh.triangles[g][1], mesh.triangles[g][2]);
        done[g] = 1;
        queue.push_back(static_cast<std::uint32_t>(g));
      }
    }
  }
  double volume = 0;
  for (const Triangle& t : mesh.triangles)
    volume += dot(mesh.vertices[t[0]], cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  if (volume < 0)
    for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

// Genus of a closed, connected, orientable triangle mesh from its Euler characteristic
// (E = 3F/2): g = (2 - V + E - F) / 2; -1 if that is not a non-negative integer.
long genus_of(const TriangleMesh& mesh) {
  const long v = static_cast<long>(mesh.vertex_count()), f = static_cast<long>(mesh.face_count());
  if (f % 2) return -1;
  const long chi = v - 3 * f / 2 + f;
  if (chi > 2 || (2 - chi) % 2) return -1;
  return (2 - chi) / 2;
}

struct Attempt {
  TriangleMesh mesh;
  std::string problem;  // empty when the mesh is valid and has the class's genus
};

Attempt mesh_once(const synth::ShapeSpec& spec, const Vec3& center, double radius, double radius_bound) {
  const Field& field = spec.field;
  synth::MesherSettings settings;
  settings.radius_bound = radius_bound;
  settings.distance_bound = std::min(kDistanceRatio * radius_bound, kFeatureDistance * spec.feature);
  // Seeds closer than the mesh spacing would only add vertices (and faces) of their own; thin
  // parts still need a few.
  const std::vector<Vec3> seeds = field.surface_seeds(1e-9 * radius, std::min(1.5 * radius_bound, 2 * spec.feature));
  Attempt a;
  try {
    a.mesh = synth::mesh_implicit_surface(field, seeds, center, radius, settings);
  } catch (const std::exception& e) {
    // CGAL gives up on rare degenerate configurations; a finer attempt samples differently.
    a.problem = std::string("the surface mesher failed: ") + e.what();
    return a;
  }
  orient(a.mesh);
  const MeshValidation v = validate_mesh(a.mesh);
  if (!v.ok()) {
    a.problem = v.message("mesh");
  } else {
    const long g = genus_of(a.mesh);
    if (g != static_cast<long>(spec.genus))
      a.problem = "genus " + std::to_string(g) + " instead of " + std::to_string(spec.genus);
  }
  return a;
}

// Meshes until the mesh is valid with the right genus and near the face target: the radius bound
// follows the face count (faces ~ 1 / r^2) and shrinks after a topological failure, and never
// returns to a radius that failed.
TriangleMesh mesh_shape(const synth::ShapeSpec& spec, std::size_t target, const std::string& class_name,
                        std::uint64_t seed) {
  Vec3 lo, hi;
  spec.field.bounds(lo, hi);
  const Vec3 center = (lo + hi) * 0.5;
  const double radius = 0.5 * norm(hi - lo) * 1.1 + 0.05;  // the surface must lie strictly inside
  const double r_max = kMaxRadiusPerFeature * spec.feature;
  double r = std::min(r_max, std::sqrt(spec.field.area() / (kAreaPerFace * static_cast<double>(target))));
  double failed_r = std::numeric_limits<double>::infinity();
  bool have_best = false;
  Attempt best;
  double best_miss = 0;
  std::string last_problem;
  double last_ratio = 0, last_r = 0;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Attempt a = mesh_once(spec, center, radius, r);
    const double ratio = static_cast<double>(a.mesh.face_count()) / static_cast<double>(target);
    if (!a.problem.empty()) {
      last_problem = a.problem;
      failed_r = std::min(failed_r, r);
      r *= 0.75;
      continue;
    }
    const double miss = std::abs(std::log(ratio));
    if (!have_best || miss < best_miss) {
      best = std::move(a);
      best_miss = miss;
      have_best = true;
    }
    if (ratio >= 1 / kFaceTolerance && ratio <= kFaceTolerance) break;
    // A coarser radius that did not reduce the faces: the features set the count (small targets).
    if (last_r > 0 && r > last_r && ratio > 0.9 * last_ratio) break;
    last_r = r;
    last_ratio = ratio;
    double next = std::min(r_max, r * std::clamp(std::sqrt(ratio), 0.5, 2.0));
    if (next >= failed_r) next = 0.9 * failed_r;
    // No room left between a radius that failed and one that gives too many faces (the
    // features need them): keep the best valid mesh.
    if (std::abs(next - r) < 0.02 * r) break;
    r = next;
  }
  if (!have_best)
    throw Error("synth: could not mesh a " + class_name + " (seed " + seed_text(seed) + ", " + std::to_string(target) +
                " faces) as a valid closed surface of genus " + std::to_string(spec.genus) + " in " +
                std::to_string(kMaxAttempts) + " attempts; last problem: " + last_problem +
                ". This is a bug in the shape generator; try another seed or a larger target");
  return std::move(best.mesh);
}

// A uniformly random rotation (Shoemake's quaternion method), scale in [1/2, 2] (log-uniform)
// and translation in [-1, 1]^3, applied about the shape's centroid.
void place(TriangleMesh& mesh, Random& rnd) {
  const double kTwoPi = 6.283185307179586;
  const double u1 = rnd.unit(), u2 = rnd.unit(), u3 = rnd.unit();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double qx = a * std::sin(kTwoPi * u2), qy = a * std::cos(kTwoPi * u2);
  const double qz = b * std::sin(kTwoPi * u3), qw = b * std::cos(kTwoPi * u3);
  const double m[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)},
                          {2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)},
                          {2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)}};
  const double scale = std::exp(rnd.uniform(std::log(0.5), std::log(2.0)));
  const Vec3 shift{rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)};
  Vec3 centroid;
  for (const Vec3& p : mesh.vertices) centroid += p;
  centroid = centroid / static_cast<double>(std::max<std::size_t>(mesh.vertices.size(), 1));
  for (Vec3& p : mesh.vertices) {
    const Vec3 d = p - centroid;
    p = Vec3{m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z, m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z,
             m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z} *
            scale +
        shift;
  }
}

void check_target(std::size_t target_faces) {
  if (target_faces < kMinFaces || target_faces > kMaxFaces)
    throw ConfigError("synth: target_faces = " + std::to_string(target_faces) + " is out of range; use " +
                      std::to_string(kMinFaces) + " to " + std::to_string(kMaxFaces) +
                      " (smaller meshes cannot keep the handles and holes that give each class its genus)");
}

}  // namespace

std::vector<std::string> synth_classes() { return synth::class_names(); }

std::size_t synth_class_genus(const std::string& class_name) { return synth::class_genus(class_name); }

std::uint64_t synth_model_seed(std::uint64_t dataset_seed, std::size_t k) {
  return synth::mix_seed(dataset_seed, static_cast<std::uint64_t>(k));
}

TriangleMesh generate_shape(const std::string& class_name, std::uint64_t seed, std::size_t target_faces) {
  synth::class_genus(class_name);  // unknown class: ConfigError before anything else
  check_target(target_faces);
  Random rnd(synth::mix_seed(seed, synth::hash_name(class_name)));
  const synth::ShapeSpec spec = synth::build_shape(class_name, rnd);
  TriangleMesh mesh = mesh_shape(spec, target_faces, class_name, seed);
  place(mesh, rnd);
  mesh.source = "synth:" + class_name + ":" + seed_text(seed);
  return mesh;
}

std::vector<SynthModel> generate_dataset(const std::string& out_dir, const SynthOptions& options,
                                         const SynthProgress& progress) {
  if (options.per_class < 1 || options.per_class > 1000)
    throw ConfigError("synth: per_class = " + std::to_string(options.per_class) + " is out of range; use 1 to 1000");
  check_target(options.target_faces);
  if (out_dir.empty()) throw ConfigError("synth: no output folder given; name the folder to write the dataset to");
  const fs::path root(out_dir);
  {
    std::error_code ec;
    if (fs::exists(root, ec) && !fs::is_directory(root, ec))
      throw ConfigError(out_dir +
                        ": is a file, not a folder; the generated dataset needs a folder of its own "
                        "(sfx synth --out, or dataset.root with dataset.generate)");
  }
  const std::vector<std::string> classes = synth_classes();
  for (const std::string& c : classes) {
    std::error_code ec;
    fs::create_directories(root / c, ec);
    if (ec || !fs::is_directory(root / c))
      throw Error((root / c).string() + ": cannot create the folder (" +
                  (ec ? ec.message() : std::string("a file of that name is in the way")) +
                  "); choose a writable output folder");
  }
  std::vector<SynthModel> models;
  const std::size_t total = classes.size() * options.per_class;
  for (const std::string& c : classes) {
    const std::size_t genus = synth_class_genus(c);
    for (std::size_t k = 1; k <= options.per_class; ++k) {
      const TriangleMesh mesh = generate_shape(c, synth_model_seed(options.seed, k), options.target_faces);
      SynthModel model{c + "/" + c + "-" + std::to_string(k) + ".off", c, genus};
      write_mesh(mesh, (root / model.file).string());
      models.push_back(model);
      if (progress) progress(models.back(), models.size(), total);
    }
  }
  const fs::path csv = root / "classes.csv";
  std::ofstream out(csv, std::ios::binary);
  out << "file,class\n";
  for (const SynthModel& m : models) out << m.file << ',' << m.class_name << '\n';
  out.close();
  if (!out) throw Error(csv.string() + ": writing the class file failed; check the free space and permissions");
  return models;
}

}  // namespace sfx
