// CGAL Surface_mesher on an implicit function (kept alone in this translation unit: it is the
// slowest file of the concern to compile).
//
// Determinism. The mesher keeps std::set / std::map of vertex and cell handles, ordered by their
// addresses, and refines in that order; with the default allocator the result would depend on
// the heap's history (the same seed would mesh differently depending on what ran before). So the
// triangulation's vertices and cells live in an arena with increasing addresses: the order of two
// handles is then the order of their allocation, a function of the input alone. Only the vertex
// and cell types declared below get the arena (CGAL_ALLOCATOR picks it by type); everything else
// keeps std::allocator, and those types live in an anonymous namespace, so no other translation
// unit can see a different definition.
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace {

// One contiguous block (untouched pages cost no memory), so addresses increase with allocation
// order. Freed memory is not reused: the arena dies with the triangulation.
class Arena {
 public:
  // Reserves `bytes`, or less down to `least` if the system refuses (strict overcommit).
  Arena(std::size_t bytes, std::size_t least) : size_(bytes) {
    while (!(base_ = static_cast<unsigned char*>(std::malloc(size_)))) {
      if (size_ / 2 < least) throw std::bad_alloc();
      size_ /= 2;
    }
  }
  ~Arena() {
    std::free(base_);
    for (void* p : overflow_) std::free(p);
  }
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  void* allocate(std::size_t bytes, std::size_t align) {
    const std::size_t a = align < 16 ? 16 : align;
    const std::size_t start = (used_ + a - 1) / a * a;
    if (start + bytes <= size_) {
      used_ = start + bytes;
      return base_ + start;
    }
    // Out of room (the estimate was too small): still correct, no longer address-ordered.
    void* p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    overflow_.push_back(p);
    return p;
  }

 private:
  unsigned char* base_ = nullptr;
  std::size_t size_ = 0, used_ = 0;
  std::vector<void*> overflow_;
};

thread_local Arena* current_arena = nullptr;

template <class T>
struct ArenaAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = ArenaAllocator<U>;
  };
  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (!current_arena) return static_cast<T*>(::operator new(n * sizeof(T)));  // not reached
    return static_cast<T*>(current_arena->allocate(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept {
    if (!current_arena) ::operator delete(p);
  }
  template <class U>
  bool operator==(const ArenaAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const ArenaAllocator<U>&) const noexcept { return false; }
};

template <class T>
struct allocator_for {
  using type = std::allocator<T>;
};
template <class T>
using synth_allocator_t = typename allocator_for<T>::type;

}  // namespace

#define CGAL_ALLOCATOR(T) ::synth_allocator_t<T>

#include <algorithm>
#include <functional>
#include <unordered_map>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Robust_circumcenter_traits_3.h>
#include <CGAL/Surface_mesh_cell_base_3.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/Surface_mesh_vertex_base_3.h>
#include <CGAL/make_surface_mesh.h>

#include <sfx/error.hpp>

#include "synth/surface_mesher.hpp"

namespace {

// The vertex and cell of CGAL's default surface-mesher triangulation, under our own names so
// that allocator_for can single them out.
template <class GT, class Vb = CGAL::Surface_mesh_vertex_base_3<GT>>
class ArenaVertex : public Vb {
 public:
  template <class TDS>
  struct Rebind_TDS {
    using Other = ArenaVertex<GT, typename Vb::template Rebind_TDS<TDS>::Other>;
  };
  using Vb::Vb;
};

template <class GT, class Cb = CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
                                   GT, CGAL::Surface_mesh_cell_base_3<GT>>>
class ArenaCell : public Cb {
 public:
  template <class TDS>
  struct Rebind_TDS {
    using Other = ArenaCell<GT, typename Cb::template Rebind_TDS<TDS>::Other>;
  };
  using Cb::Cb;
};

template <class GT, class Vb>
struct allocator_for<ArenaVertex<GT, Vb>> {
  using type = ArenaAllocator<ArenaVertex<GT, Vb>>;
};
template <class GT, class Cb>
struct allocator_for<ArenaCell<GT, Cb>> {
  using type = ArenaAllocator<ArenaCell<GT, Cb>>;
};

using K = CGAL::Robust_circumcenter_traits_3<CGAL::Exact_predicates_inexact_constructions_kernel>;
using Tds = CGAL::Triangulation_data_structure_3<ArenaVertex<K>, ArenaCell<K>>;
using Tr = CGAL::Delaunay_triangulation_3<K, Tds>;
using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
using Point = K::Point_3;
using FT = K::FT;
using Surface = CGAL::Implicit_surface_3<K, std::function<FT(Point)>>;

// Arena bytes per expected face. The triangulation uses about 800 (measured, 4000 to 14000
// faces); the rest is address space that is never touched, so it costs no memory.
constexpr std::size_t kArenaBytesPerFace = 8192;
constexpr std::size_t kArenaUsedPerFace = 800;
constexpr std::size_t kArenaMinBytes = std::size_t(16) << 20;

struct ArenaScope {
  explicit ArenaScope(Arena& a) : previous(current_arena) { current_arena = &a; }
  ~ArenaScope() { current_arena = previous; }
  Arena* previous;
};

}  // namespace

namespace sfx::synth {

TriangleMesh mesh_implicit_surface(const Field& field, const std::vector<Vec3>& seeds, const Vec3& center,
                                   double radius, const MesherSettings& settings) {
  if (seeds.size() < 4)
    throw Error("synth: the surface mesher needs at least 4 seed points, got " + std::to_string(seeds.size()));
  // Faces ~ area / r^2 (the area estimate errs high); curvature refinement can add more.
  const std::size_t expected_faces =
      static_cast<std::size_t>(field.area() / (settings.radius_bound * settings.radius_bound)) + 1;
  Arena arena(std::max(kArenaMinBytes, expected_faces * kArenaBytesPerFace),
              std::max(kArenaMinBytes, 4 * expected_faces * kArenaUsedPerFace));
  TriangleMesh mesh;
  {
    ArenaScope scope(arena);
    Tr tr;
    std::vector<Point> points;
    points.reserve(seeds.size());
    for (const Vec3& s : seeds) points.emplace_back(s.x, s.y, s.z);
    // Our own seeds instead of make_surface_mesh's: those come from CGAL's global random source,
    // which would also make the output depend on what ran before in the process.
    tr.insert(points.begin(), points.end());
    C2t3 complex(tr);

    std::function<FT(Point)> function = [&field](const Point& p) { return field.value({p.x(), p.y(), p.z()}); };
    Surface surface(function, K::Sphere_3(Point(center.x, center.y, center.z), radius * radius),
                    settings.relative_error);
    CGAL::Surface_mesh_default_criteria_3<Tr> criteria(settings.angle_bound, settings.radius_bound,
                                                       settings.distance_bound);
    CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag(), 0);

    // Vertices numbered in order of first use; the complex's facet order is deterministic.
    std::unordered_map<const void*, VertexId> index;
    auto vertex_id = [&](const Tr::Vertex_handle& v) {
      const auto [it, inserted] = index.emplace(&*v, static_cast<VertexId>(mesh.vertices.size()));
      if (inserted) mesh.vertices.push_back({v->point().x(), v->point().y(), v->point().z()});
      return it->second;
    };
    mesh.triangles.reserve(complex.number_of_facets());
    for (auto f = complex.facets_begin(); f != complex.facets_end(); ++f) {
      const Tr::Cell_handle c = f->first;
      const int i = f->second;
      mesh.triangles.push_back({vertex_id(c->vertex((i + 1) & 3)), vertex_id(c->vertex((i + 2) & 3)),
                                vertex_id(c->vertex((i + 3) & 3))});
    }
  }  // the triangulation goes before its arena
  return mesh;
}

}  // namespace sfx::synth
