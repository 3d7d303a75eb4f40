// Deterministic damage to a valid mesh, for tests and robustness experiments (paper §7.2: a model
// against its 10%-vertex simplification). Named degradations with schemas, like preprocess steps,
// so that an experiment can write `degrade: [{punch-holes: {count: 3}}]`. Randomized steps take a
// `seed`: the same mesh, steps and seeds give the same soup on every platform.
//
//   punch-holes       removes the faces within a Euclidean radius of `count` random vertices;
//                     radii spread over [min_radius, max_radius] (relative to the bbox diagonal);
//                     a hole that would cut off a part or a handle is drawn elsewhere
//   split-components  adds `count` small closed shells (octahedra) far from the mesh
//   flip-faces        reverses the orientation of a fraction of the faces
//   to-soup           one vertex copy per face corner; optionally shuffles and duplicates faces
//   sample-points     area-weighted surface samples with normals (a point cloud: no faces)
//   simplify          quadric edge collapse keeping a fraction of the vertices (shared with
//                     preprocess)
//   noise             moves every vertex along its normal by a seeded uniform amount
#pragma once

#include <sfx/mesh/mesh_io.hpp>
#include <sfx/params.hpp>
#include <string>
#include <vector>

namespace sfx {

struct DegradeStepInfo {
  std::string name;
  std::string doc;
  std::vector<ParamSpec> schema;
};

// punch-holes, split-components, flip-faces, to-soup, sample-points, simplify, noise.
const std::vector<DegradeStepInfo>& degrade_steps();
const DegradeStepInfo* find_degrade_step(const std::string& name);  // nullptr if unknown

struct DegradeStep {
  std::string name;
  Params params;  // complete; includes `seed` where randomness is used
};

// Applies the degradations in order to a valid mesh; returns a soup (faces empty and normals set
// after sample-points, which must then be the last step). Throws MeshError naming mesh.source
// and the step when a step cannot apply.
PolygonSoup degrade(const TriangleMesh& mesh, const std::vector<DegradeStep>& steps);

}  // namespace sfx
