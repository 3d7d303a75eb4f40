// The project's own dataset, generated on the spot: closed, single-component, consistently
// oriented 2-manifold triangle meshes in six classes with real intra-class variation (after the
// database of the paper's section 7.1), so that the whole method can be run without downloads.
//
//   biped    articulated humanoids in varied poses (arm and leg angles, bent knees/elbows)  genus 0
//   fourleg  four-legged animals: body, chest, neck and head, four legs, tail               genus 0
//   cup      a hollow cup with a handle; height, radius, wall, lip/foot and handle vary     genus 1
//   glasses  spectacles: two rims joined by a bridge, two temples with ear bends           genus 2
//   teddy    round body, big head with ears and snout, fat limbs                            genus 0
//   part     CAD-like parts with two through holes: plate, L-bracket or flanged cylinder    genus 2
//
// Each shape is a smooth union of skeleton primitives (capsules, ellipsoids, torus arcs, rounded
// boxes and cylinders, minus rounded cylinders for cavities and holes), meshed with CGAL's
// surface mesher, checked (validate_mesh and the class's genus, re-meshed finer if either fails)
// and finally moved by a random similarity (rotation, uniform scale, translation).
// Everything is a function of the seed: the same seed gives byte-identical files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>

namespace sfx {

struct SynthOptions {
  std::size_t per_class = 6;        // models per class (1 .. 1000)
  std::uint64_t seed = 1;           // dataset seed
  std::size_t target_faces = 4000;  // faces per model (1000 .. 1000000); see generate_shape
};

struct SynthModel {
  std::string file;  // path relative to the output folder, as in classes.csv
  std::string class_name;
  std::size_t genus;
};

// Called after each model is written (model, how many are done, how many in all).
using SynthProgress = std::function<void(const SynthModel&, std::size_t, std::size_t)>;

// Writes DIR/<class>/<class>-<k>.off (k = 1 .. per_class) and DIR/classes.csv (`file,class`,
// paths relative to DIR), creating folders as needed and replacing files of the same names;
// returns what it wrote, in classes.csv order. Model k of a class is
// generate_shape(class, synth_model_seed(options.seed, k), options.target_faces).
// Throws ConfigError for bad options, Error when the folder or a file cannot be written.
std::vector<SynthModel> generate_dataset(const std::string& out_dir, const SynthOptions& options,
                                         const SynthProgress& progress = {});

// One shape of a class, with about target_faces faces (within 40% from about 3000 faces up;
// below that, classes with thin parts keep a floor of 1400 to 2500 faces so that their handles,
// rims and limbs stay intact). Throws ConfigError for an unknown class or a target outside
// 1000 .. 1000000; Error if no valid mesh of the class's genus could be made (a bug).
TriangleMesh generate_shape(const std::string& class_name, std::uint64_t seed, std::size_t target_faces);

// The class names, in the order generate_dataset writes them.
std::vector<std::string> synth_classes();

// The genus every shape of the class has. Throws ConfigError for an unknown class.
std::size_t synth_class_genus(const std::string& class_name);

// The seed of model k (1-based) of every class in the dataset with seed `dataset_seed`.
std::uint64_t synth_model_seed(std::uint64_t dataset_seed, std::size_t k);

}  // namespace sfx
