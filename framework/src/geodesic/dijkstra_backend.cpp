// GeodesicMethod::dijkstra: shortest paths along mesh edges (paper §4.2 uses it for f4). An upper
// bound on the surface geodesic distance whose error depends on the edge directions.
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include <sfx/mesh_geometry.hpp>

#include "geodesic/backend.hpp"

namespace sfx::detail {
namespace {

class DijkstraBackend final : public GeodesicSolver::Backend {
 public:
  explicit DijkstraBackend(const TriangleMesh& mesh) : adjacency_(vertex_adjacency(mesh)) {}

  std::vector<double> distances(const std::vector<VertexId>& sources) override {
    const std::size_t n = adjacency_.offsets.size() - 1;
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, VertexId>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (VertexId s : sources) {
      dist[s] = 0;
      queue.push({0.0, s});
    }
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;  // stale entry
      for (std::size_t k = adjacency_.offsets[v]; k < adjacency_.offsets[v + 1]; ++k) {
        const VertexId u = adjacency_.neighbors[k];
        const double du = d + adjacency_.lengths[k];
        if (du < dist[u]) {
          dist[u] = du;
          queue.push({du, u});
        }
      }
    }
    return dist;  // the solver checked connectivity, so every entry is finite
  }

 private:
  VertexAdjacency adjacency_;
};

}  // namespace

std::unique_ptr<GeodesicSolver::Backend> make_dijkstra_backend(const TriangleMesh& mesh) {
  return std::make_unique<DijkstraBackend>(mesh);
}

}  // namespace sfx::detail
