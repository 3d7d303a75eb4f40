// Helpers shared by the mapping tests: the pipeline's normalization, a symmetry-breaking
// deformation, and the built-in mapping plugins by name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>
#include <sfx/plugin.hpp>

#include "support/builtin_plugins.hpp"

namespace sfx::testing {

// What the framework does before any plugin runs: centre of the minimal enclosing sphere to the
// origin, radius 1.
TriangleMesh renormalize(const TriangleMesh& mesh);

// A smooth, asymmetric displacement (amplitude `amount` times the mesh's extent) that breaks the
// symmetries of analytic shapes, so that sampling has no exact ties.
TriangleMesh deformed(const TriangleMesh& mesh, double amount = 0.03);

// Great-circle distance on the sphere of radius |a| centred at the origin.
double great_circle(const Vec3& a, const Vec3& b);

// The built-in plugin `name` (must be a mapping plugin), its factory called with the schema's
// defaults overridden by `overrides`.
std::unique_ptr<MappingFunction> make_builtin_mapping(const std::string& name, const Params& overrides = {});

}  // namespace sfx::testing
