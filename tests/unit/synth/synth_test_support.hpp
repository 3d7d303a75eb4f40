// Independent mesh facts for the synth tests (computed here, not by the generator).
#pragma once

#include <array>
#include <string>

#include <sfx/mesh.hpp>

#include "support/temp_dir.hpp"

namespace synth_test {

// V - E + F, counting each undirected edge once.
long euler_characteristic(const sfx::TriangleMesh& mesh);
// Directed edges that break "closed, consistently oriented 2-manifold": each a->b must occur
// once and b->a once (a vertex fan that is not one disc is not checked here). 0 when sound.
std::size_t bad_directed_edges(const sfx::TriangleMesh& mesh);
// Connected components through shared edges.
std::size_t edge_components(const sfx::TriangleMesh& mesh);
// Signed enclosed volume (positive when faces are counter-clockwise seen from outside).
double signed_volume(const sfx::TriangleMesh& mesh);
// Eigenvalues (ascending) of the vertex covariance divided by their sum: invariant under
// rotation, translation and uniform scale, so it changes only when the shape itself does.
std::array<double, 3> shape_moments(const sfx::TriangleMesh& mesh);
std::string read_file(const std::string& path);

// The message of the E that f() throws; "<no exception>" if it returns (other exceptions pass).
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<no exception>";
}

using ScratchDir = sfx::testing::TempDir;

}  // namespace synth_test
