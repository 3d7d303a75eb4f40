// GeodesicMethod::dijkstra: shortest paths along mesh edges (paper §4.2 uses it for f4). An upper
// bound on the surface geodesic distance whose error depends on the edge directions. It is also
// the heat backend's upper clamp, once per heat query (48 per f3), hence the tuned queue.
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_geometry.hpp>

#include "geodesic/backend.hpp"

namespace sfx::detail {
namespace {

// Indexed 4-ary min-heap with decrease-key: at most one entry per vertex (a lazy binary heap
// holds one per relaxation, about three times as many), and shallower. The distances it yields
// do not depend on the queue: with positive edge lengths each final distance is the minimum over
// the neighbours u of dist(u) + |uv|, a fixed point of the graph alone.
class DijkstraBackend final : public MeshGeodesicSolver::Backend {
 public:
  explicit DijkstraBackend(const TriangleMesh& mesh) : adjacency_(vertex_adjacency(mesh)) {
    const std::size_t n = adjacency_.offsets.size() - 1;
    if (adjacency_.offsets.back() >= kNotQueued)
      throw MeshError("geodesic distances (dijkstra): " + (mesh.source.empty() ? std::string("mesh") : mesh.source) +
                      ": " + std::to_string(adjacency_.offsets.back()) +
                      " directed edges exceed the 2^32-1 this solver indexes; split the mesh");
    offsets_.assign(adjacency_.offsets.begin(), adjacency_.offsets.end());
    position_.assign(n, kNotQueued);
    heap_.reserve(n);
  }

  std::vector<double> distances(const std::vector<VertexId>& sources) override {
    const std::size_t n = position_.size();
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    heap_.clear();
    for (VertexId s : sources) {
      dist[s] = 0;
      push_or_decrease(s, 0.0);
    }
    const std::uint32_t* offsets = offsets_.data();
    const VertexId* neighbors = adjacency_.neighbors.data();
    const double* lengths = adjacency_.lengths.data();
    while (!heap_.empty()) {
      const Entry top = pop();
      const double d = top.key;
      for (std::uint32_t k = offsets[top.vertex]; k < offsets[top.vertex + 1]; ++k) {
        const VertexId u = neighbors[k];
        const double du = d + lengths[k];
        if (du < dist[u]) {
          dist[u] = du;
          push_or_decrease(u, du);
        }
      }
    }
    return dist;  // the solver checked connectivity, so every entry is finite
  }

 private:
  struct Entry {
    double key;
    VertexId vertex;
  };
  static constexpr std::uint32_t kNotQueued = std::numeric_limits<std::uint32_t>::max();

  void place(std::uint32_t i, const Entry& e) {
    heap_[i] = e;
    position_[e.vertex] = i;
  }

  void sift_up(std::uint32_t i, Entry e) {
    while (i > 0) {
      const std::uint32_t parent = (i - 1) / 4;
      if (!(e.key < heap_[parent].key)) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }

  void push_or_decrease(VertexId v, double key) {
    std::uint32_t i = position_[v];
    if (i == kNotQueued) {
      i = static_cast<std::uint32_t>(heap_.size());
      heap_.push_back({key, v});
    }
    sift_up(i, {key, v});
  }

  Entry pop() {
    const Entry top = heap_[0];
    position_[top.vertex] = kNotQueued;
    const Entry last = heap_.back();
    heap_.pop_back();
    const auto size = static_cast<std::uint32_t>(heap_.size());
    if (size > 0) {
      std::uint32_t i = 0;
      for (;;) {
        const std::uint32_t first = 4 * i + 1;
        if (first >= size) break;
        std::uint32_t best = first;
        const std::uint32_t end = first + 4 < size ? first + 4 : size;
        for (std::uint32_t c = first + 1; c < end; ++c)
          if (heap_[c].key < heap_[best].key) best = c;
        if (!(heap_[best].key < last.key)) break;
        place(i, heap_[best]);
        i = best;
      }
      place(i, last);
    }
    return top;
  }

  VertexAdjacency adjacency_;
  std::vector<std::uint32_t> offsets_;   // adjacency offsets, 32-bit (halves their cache traffic)
  std::vector<std::uint32_t> position_;  // heap slot of each queued vertex, else kNotQueued
  std::vector<Entry> heap_;
};

}  // namespace

std::unique_ptr<MeshGeodesicSolver::Backend> make_dijkstra_backend(const TriangleMesh& mesh) {
  return std::make_unique<DijkstraBackend>(mesh);
}

}  // namespace sfx::detail
