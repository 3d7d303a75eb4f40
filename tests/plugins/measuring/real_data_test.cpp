// Every measuring plugin on a few real SHREC 2007 meshes (genus 0, genus 1, the largest one).
#include "real_data_support.hpp"

TEST_CASE("measuring plugins on real meshes: one finite, consistent value per node", "[measuring][real]") {
  for (int index : {1, 21, 305}) {
    INFO(sfx::test::dataset_mesh(index));
    sfx::test::check_measures_on_mesh(sfx::load_mesh(sfx::test::dataset_mesh(index)));
  }
}
