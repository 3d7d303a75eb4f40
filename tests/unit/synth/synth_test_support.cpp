#include "synth_test_support.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace synth_test {

using sfx::TriangleMesh;
using sfx::Vec3;

long euler_characteristic(const TriangleMesh& mesh) {
  std::set<std::pair<sfx::VertexId, sfx::VertexId>> edges;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) edges.insert(std::minmax(t[i], t[(i + 1) % 3]));
  return static_cast<long>(mesh.vertices.size()) - static_cast<long>(edges.size()) +
         static_cast<long>(mesh.triangles.size());
}

std::size_t bad_directed_edges(const TriangleMesh& mesh) {
  std::map<std::pair<sfx::VertexId, sfx::VertexId>, int> count;
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) ++count[{t[i], t[(i + 1) % 3]}];
  std::size_t bad = 0;
  for (const auto& [edge, n] : count) {
    const auto back = count.find({edge.second, edge.first});
    if (n != 1 || back == count.end() || back->second != 1) ++bad;
  }
  return bad;
}

std::size_t edge_components(const TriangleMesh& mesh) {
  std::vector<std::size_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::set<std::size_t> roots;
  for (const auto& t : mesh.triangles) roots.insert(find(t[0]));
  return roots.size();
}

double signed_volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles)
    v += sfx::dot(mesh.vertices[t[0]], sfx::cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return v / 6;
}

std::array<double, 3> shape_moments(const TriangleMesh& mesh) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Vec3& p : mesh.vertices) mean += Eigen::Vector3d(p.x, p.y, p.z);
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : mesh.vertices) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d ev = solver.eigenvalues();
  const double sum = ev.sum();
  return {ev[0] / sum, ev[1] / sum, ev[2] / sum};
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace synth_test
