// Every measuring plugin on all 400 SHREC 2007 meshes (label `dataset`).
#include "real_data_support.hpp"

TEST_CASE("measuring plugins on the whole SHREC 2007 dataset", "[measuring][dataset]") {
  int refused = 0;
  for (int index = 1; index <= 400; ++index) {
    INFO(sfx::test::dataset_mesh(index));
    sfx::TriangleMesh mesh;
    try {
      mesh = sfx::load_mesh(sfx::test::dataset_mesh(index));
    } catch (const sfx::MeshError& e) {
      // The loader's business, not the measures': count it, and keep it rare.
      WARN(e.what());
      ++refused;
      continue;
    }
    sfx::test::check_measures_on_mesh(mesh);
  }
  CHECK(refused <= 4);
}
