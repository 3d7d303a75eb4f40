// The classes of the synthetic dataset: each builder draws one shape's proportions and pose
// from the random source and returns its implicit field with the genus it is built to have.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "synth/implicit.hpp"
#include "synth/random.hpp"

namespace sfx::synth {

struct ShapeSpec {
  Field field;
  std::size_t genus = 0;
  std::string variant;  // e.g. "plate" / "bracket" / "flange" for parts; empty otherwise
  // Smallest radius of the parts that carry the shape's genus or identity (a handle's tube, a
  // plate's half thickness, a hole, a thin limb): the mesh must resolve these whatever the target.
  double feature = 1.0;
};

// In the order generate_dataset writes them.
const std::vector<std::string>& class_names();

// The genus of every shape of the class. Throws ConfigError for an unknown class (naming the
// known ones), as does build_shape.
std::size_t class_genus(const std::string& class_name);

ShapeSpec build_shape(const std::string& class_name, Random& random);

}  // namespace sfx::synth
