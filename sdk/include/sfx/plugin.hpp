// The plugin interface: four kinds of plugins (mapping, measuring and distance functions, and
// whole-mesh shape descriptors),
// their descriptors, and the entry point a plugin library exports.
//
// A plugin library is one .cpp (or a few) that ends with
//
//   SFX_PLUGIN_LIBRARY(my_library, "1.0.0") {
//     registrar.add(sfx::make_measuring_plugin<MyMeasure>({"my-measure", library_version, ...}));
//   }
//
// The body sees `library_version` (the macro's second argument): a library with one plugin gives
// it as the plugin's version, so that the version is stated once.
//
// Built by sfx_add_plugin() it becomes a shared library exporting `sfx_plugin_info` through
// BOOST_DLL_ALIAS; compiled without SFX_PLUGIN_SHARED_LIBRARY (e.g. into a test) it only defines
// `void sfx_register_my_library(sfx::Registrar&)`, which the test calls directly.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <typeinfo>
#include <variant>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/mesh.hpp>
#include <sfx/params.hpp>
#include <sfx/scalar_field.hpp>
#include <sfx/size_function.hpp>
#include <sfx/skeletal_graph.hpp>
#include <sfx/version.hpp>

namespace sfx {

enum class PluginKind { mapping = 0, measuring = 1, distance = 2, descriptor = 3 };

const char* to_string(PluginKind kind);

// Per-mesh quantities several plugins need, computed once per mesh on first use and shared by
// every plugin evaluated on that mesh (thread-safe).
class MeshContext {
 public:
  virtual ~MeshContext() = default;
  // Centres of the faces of the mesh's minimal oriented bounding box, ordered by increasing
  // face area: (0,1), (2,3), (4,5) are the opposite pairs P1..P6 of paper §4.3.
  virtual const std::array<Vec3, 6>& box_face_centers() const = 0;

  // A per-mesh object several plugins can share, such as a factorized operator: the first call
  // with `key` runs make() and keeps its result as long as the context lives; every later call
  // with that key, from any plugin and any thread, returns the same object (concurrent first
  // calls wait for the one make()). If make() throws, nothing is kept and the next call retries.
  // The key names the object and every parameter it depends on besides the mesh, so equal keys
  // mean equal objects (e.g. "sfx.geodesic-solver/heat"); T must match the first caller's type
  // (else PluginError).
  template <class T, class Make>
  std::shared_ptr<const T> shared(const std::string& key, Make make) const {
    return std::static_pointer_cast<const T>(shared_object(
        key, typeid(T), [&]() -> std::shared_ptr<const void> { return std::shared_ptr<const T>(make()); }));
  }

  // The type-erased form of shared(), which is what implementations provide.
  virtual std::shared_ptr<const void> shared_object(const std::string& key, const std::type_info& type,
                                                    const std::function<std::shared_ptr<const void>()>& make) const = 0;
};

// A context for `mesh` (which must outlive it), the same kind the framework gives plugins: for a
// plugin evaluated without one (MappingFunction::evaluate, SizeGraphInput::context null, tests).
std::unique_ptr<MeshContext> make_mesh_context(const TriangleMesh& mesh);

// f: mesh vertices -> R. The mesh is validated and normalized into the unit sphere.
// Must be invariant under the transformations the plugin's doc claims. Implementations are
// called concurrently on different meshes: evaluate() must not mutate shared state.
class MappingFunction {
 public:
  virtual ~MappingFunction() = default;
  virtual ScalarField evaluate(const TriangleMesh& mesh) const = 0;
  // What the framework calls: the same, with the context of `mesh` (the mesh the context was made
  // for), through which plugins can share per-mesh work; the result must equal evaluate(mesh).
  // Override it only to use the context.
  virtual ScalarField evaluate_in(const TriangleMesh& mesh, const MeshContext& context) const {
    (void)context;
    return evaluate(mesh);
  }
};

// What a measuring function sees: the normalized mesh, the mapping function on it, the
// skeletal graph it induced and (when the framework provides it) the mesh's shared context.
struct SizeGraphInput {
  const TriangleMesh& mesh;
  const ScalarField& f;
  const SkeletalGraph& graph;
  const MeshContext* context = nullptr;
};

// φ: nodes of G^f -> R. Returns one finite value per node, in node order.
class MeasuringFunction {
 public:
  virtual ~MeasuringFunction() = default;
  virtual std::vector<double> evaluate(const SizeGraphInput& input) const = 0;
};

// A distance between size functions. Must be symmetric, and thread-safe (called concurrently
// from the distance-matrix workers).
class Distance {
 public:
  virtual ~Distance() = default;
  virtual double evaluate(const SizeFunction& a, const SizeFunction& b) const = 0;
};

// A whole-mesh shape descriptor (mesh -> feature vector) with its own distance: the baselines a
// size function is compared with (D2 shape distributions, spherical harmonics, ...). A descriptor
// takes part in matrices, evaluation, the sweep and fusion like a size-function descriptor.
// evaluate() sees the validated mesh normalised into the unit sphere; both calls are made
// concurrently from several threads and must not mutate shared state.
class ShapeDescriptor {
 public:
  virtual ~ShapeDescriptor() = default;
  virtual std::vector<double> evaluate(const TriangleMesh& mesh, const MeshContext& context) const = 0;
  // Symmetric, >= 0 (or +inf: incomparable) on two outputs of evaluate().
  virtual double distance(const std::vector<double>& a, const std::vector<double>& b) const = 0;
};

using MappingFactory = std::function<std::unique_ptr<MappingFunction>(const Params&)>;
using MeasuringFactory = std::function<std::unique_ptr<MeasuringFunction>(const Params&)>;
using DistanceFactory = std::function<std::unique_ptr<Distance>(const Params&)>;
using DescriptorFactory = std::function<std::unique_ptr<ShapeDescriptor>(const Params&)>;
using PluginFactory = std::variant<MappingFactory, MeasuringFactory, DistanceFactory, DescriptorFactory>;

// Everything the framework knows about one plugin. The factory receives Params already
// checked against `params`.
struct PluginDescriptor {
  std::string name;     // kebab-case, equal to the plugin's folder name
  std::string version;  // the plugin's own version (part of cache keys)
  std::string summary;  // one line
  std::string doc;      // definition, invariances, references
  std::vector<ParamSpec> params;
  PluginFactory factory;

  PluginKind kind() const { return static_cast<PluginKind>(factory.index()); }
};

// Descriptor without its factory, filled in by the make_*_plugin helpers.
struct PluginMetadata {
  std::string name, version, summary, doc;
  std::vector<ParamSpec> params;
};

template <class T>
PluginDescriptor make_mapping_plugin(PluginMetadata meta) {
  return {std::move(meta.name),
          std::move(meta.version),
          std::move(meta.summary),
          std::move(meta.doc),
          std::move(meta.params),
          MappingFactory([](const Params& p) -> std::unique_ptr<MappingFunction> { return std::make_unique<T>(p); })};
}

template <class T>
PluginDescriptor make_measuring_plugin(PluginMetadata meta) {
  return {
      std::move(meta.name),
      std::move(meta.version),
      std::move(meta.summary),
      std::move(meta.doc),
      std::move(meta.params),
      MeasuringFactory([](const Params& p) -> std::unique_ptr<MeasuringFunction> { return std::make_unique<T>(p); })};
}

template <class T>
PluginDescriptor make_distance_plugin(PluginMetadata meta) {
  return {std::move(meta.name),
          std::move(meta.version),
          std::move(meta.summary),
          std::move(meta.doc),
          std::move(meta.params),
          DistanceFactory([](const Params& p) -> std::unique_ptr<Distance> { return std::make_unique<T>(p); })};
}

template <class T>
PluginDescriptor make_descriptor_plugin(PluginMetadata meta) {
  return {
      std::move(meta.name),
      std::move(meta.version),
      std::move(meta.summary),
      std::move(meta.doc),
      std::move(meta.params),
      DescriptorFactory([](const Params& p) -> std::unique_ptr<ShapeDescriptor> { return std::make_unique<T>(p); })};
}

// Receives a library's plugins. add() validates the descriptor (name, version, schema) and
// throws PluginError on a malformed one or a duplicate name.
class Registrar {
 public:
  virtual ~Registrar() = default;
  virtual void add(PluginDescriptor descriptor) = 0;
};

using RegisterFunction = void (*)(Registrar&);

// What a plugin library's `sfx_plugin_info` entry returns. The first two members keep their
// place in every API version so that a mismatch can always be read and reported.
struct PluginInfo {
  std::uint32_t api_version;  // SFX_PLUGIN_API_VERSION the library was built with
  const char* abi_tag;        // SFX_ABI_TAG the library was built with
  const char* library_name;
  const char* library_version;
  RegisterFunction register_plugins;
};

using PluginInfoFunction = const PluginInfo*();

}  // namespace sfx

// The exported entry's name, looked up by the loader.
#define SFX_PLUGIN_ENTRY_NAME "sfx_plugin_info"

#if defined(SFX_PLUGIN_SHARED_LIBRARY)
#include <boost/dll/alias.hpp>
#define SFX_DETAIL_PLUGIN_ENTRY(ID, VERSION)                                                                    \
  namespace {                                                                                                   \
  const ::sfx::PluginInfo* sfx_plugin_info_impl() {                                                             \
    static const ::sfx::PluginInfo info{SFX_PLUGIN_API_VERSION, SFX_ABI_TAG, #ID, VERSION, &sfx_register_##ID}; \
    return &info;                                                                                               \
  }                                                                                                             \
  }                                                                                                             \
  BOOST_DLL_ALIAS(sfx_plugin_info_impl, sfx_plugin_info)
#else
#define SFX_DETAIL_PLUGIN_ENTRY(ID, VERSION)
#endif

// Defines `void sfx_register_ID(sfx::Registrar& registrar)`, `const char* sfx_library_version_ID()`
// and, in a shared build, the library's exported entry. The body that follows the macro receives
// `registrar` and `const char* library_version` (= VERSION).
// (In-tree, sfx_add_plugin compiles the source once without the entry and adds the entry from a
// generated unit that calls those two functions, so the tests' static bundle reuses the objects.)
#define SFX_PLUGIN_LIBRARY(ID, VERSION)                                                                 \
  void sfx_register_##ID(::sfx::Registrar& registrar);                                                  \
  const char* sfx_library_version_##ID();                                                               \
  const char* sfx_library_version_##ID() { return VERSION; }                                            \
  SFX_DETAIL_PLUGIN_ENTRY(ID, VERSION)                                                                  \
  static void sfx_detail_register_##ID(::sfx::Registrar& registrar, const char* library_version);       \
  void sfx_register_##ID(::sfx::Registrar& registrar) { sfx_detail_register_##ID(registrar, VERSION); } \
  static void sfx_detail_register_##ID(::sfx::Registrar& registrar, [[maybe_unused]] const char* library_version)
