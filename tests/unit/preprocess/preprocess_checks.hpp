// Shared helpers of the preprocess tests: a mesh as a soup, the size function the tests compare
// (f = distance from the area barycenter, phi = region mean of f, 15 levels), and distances
// between vertex sets.
#pragma once

#include <sfx/mesh/mesh_io.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <sfx/size_function.hpp>
#include <string>
#include <vector>

namespace sfx::testing {

PolygonSoup soup_of(const TriangleMesh& mesh);

// Step with some parameters set (the rest filled with defaults by preprocess()).
PreprocessStep step(const std::string& name, const Params& params = {});
Params params(std::initializer_list<std::pair<const char*, ParamValue>> values);

// Size function of (G^f, phi) with f = |p - area barycenter| and phi = region mean of f.
SizeFunction barycenter_size_function(const TriangleMesh& mesh);

// max over a of min over b |a - b| (brute force: small meshes only, or a stride on `a`).
double directed_hausdorff(const std::vector<Vec3>& a, const std::vector<Vec3>& b, std::size_t stride = 1);

// The counter `key` of the report's step `index`; fails the test if missing.
double change(const PreprocessReport& report, std::size_t index, const std::string& key);

}  // namespace sfx::testing
