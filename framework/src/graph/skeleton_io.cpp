// Skeletal graphs for people: OBJ centerlines and PLY region colourings.
#include <sfx/graph/skeleton.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <unordered_set>

#include <sfx/error.hpp>

namespace sfx {
namespace {

// Write to path + ".tmp" and rename, so readers never see a half-written file.
void write_atomically(const std::string& path, const std::string& what,
                      const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw Error("cannot write " + what + " '" + path + "': opening '" + tmp + "' failed: " + std::strerror(errno) +
                  "; check that the directory exists and is writable");
    }
    out.precision(12);
    body(out);
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error("cannot write " + what + " '" + path + "': writing '" + tmp + "' failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error("cannot write " + what + " '" + path + "': renaming '" + tmp + "' failed: " + reason);
  }
}

std::array<unsigned char, 3> hsv_to_rgb(double h, double s, double v) {
  const double c = v * s, hp = h * 6.0, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  auto byte = [&](double u) { return static_cast<unsigned char>(std::lround(255.0 * (u + m))); };
  return {byte(r), byte(g), byte(b)};
}

// Distinct colours: golden-ratio hue steps, cycling saturation/value; collisions are skipped.
std::vector<std::array<unsigned char, 3>> region_colors(std::size_t n) {
  std::vector<std::array<unsigned char, 3>> colors;
  colors.reserve(n);
  std::unordered_set<std::uint32_t> used;
  const double sat[3] = {0.85, 0.55, 1.0}, val[2] = {0.95, 0.7};
  for (std::size_t i = 0; colors.size() < n; ++i) {
    const double hue = std::fmod(0.61803398874989485 * double(i), 1.0);
    const auto c = hsv_to_rgb(hue, sat[i % 3], val[(i / 3) % 2]);
    const std::uint32_t key = (std::uint32_t(c[0]) << 16) | (std::uint32_t(c[1]) << 8) | c[2];
    if (used.insert(key).second || i > 64 * n + 1024) colors.push_back(c);
  }
  return colors;
}

}  // namespace

void write_skeleton_obj(const SkeletalGraph& graph, const std::string& path, bool contours) {
  write_atomically(path, "skeleton OBJ", [&](std::ostream& out) {
    out << "# sfx skeletal graph: " << graph.node_count() << " nodes, " << graph.arc_count() << " arcs, "
        << graph.levels.size() << " levels in (" << graph.f_min << ", " << graph.f_max << ")\n";
    out << "o skeleton\n";
    for (const auto& node : graph.nodes)
      out << "v " << node.barycenter.x << ' ' << node.barycenter.y << ' ' << node.barycenter.z << '\n';
    for (const auto& arc : graph.arcs) out << "l " << arc.lower + 1 << ' ' << arc.upper + 1 << '\n';
    if (!contours) return;
    out << "o contours\n";
    std::size_t base = graph.node_count();
    for (std::size_t a = 0; a < graph.arcs.size(); ++a) {
      const auto& line = graph.arcs[a].polyline;
      out << "g contour_" << a << "_level_" << graph.arcs[a].level << '\n';
      for (const auto& p : line) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
      if (line.size() >= 2) {
        out << 'l';
        for (std::size_t i = 0; i < line.size(); ++i) out << ' ' << base + i + 1;
        out << ' ' << base + 1 << '\n';  // closed
      }
      base += line.size();
    }
  });
}

void write_region_ply(const TriangleMesh& mesh, const ScalarField& f, const SkeletalGraph& graph,
                      const std::string& path) {
  const auto regions = face_regions(mesh, f, graph);
  const auto colors = region_colors(graph.node_count());
  write_atomically(path, "region PLY", [&](std::ostream& out) {
    out << "ply\nformat ascii 1.0\n"
        << "comment sfx skeletal graph regions: " << graph.node_count() << " nodes\n"
        << "element vertex " << mesh.vertex_count() << "\n"
        << "property double x\nproperty double y\nproperty double z\n"
        << "element face " << mesh.face_count() << "\n"
        << "property list uchar int vertex_indices\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "end_header\n";
    for (const auto& p : mesh.vertices) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (std::size_t t = 0; t < mesh.face_count(); ++t) {
      const auto& tri = mesh.triangles[t];
      const auto& c = colors[regions[t]];
      out << "3 " << tri[0] << ' ' << tri[1] << ' ' << tri[2] << ' ' << int(c[0]) << ' ' << int(c[1]) << ' '
          << int(c[2]) << '\n';
    }
  });
}

}  // namespace sfx
