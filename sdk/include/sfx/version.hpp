// sfx version, plugin API version and ABI tag.
#pragma once

#include <boost/version.hpp>

#define SFX_VERSION_MAJOR 0
#define SFX_VERSION_MINOR 1
#define SFX_VERSION_PATCH 0
#define SFX_VERSION_STRING "0.1.0"

// Bumped whenever anything a plugin sees (this folder) changes incompatibly.
// The loader requires an exact match.
// 2: MeshContext::shared_object, MappingFunction::evaluate_in.
// 3: sfx/region_measures.hpp, sfx/geodesic_solver.hpp (abstract GeodesicSolver, shared per mesh),
//    check_skeletal_graph in sfx/skeletal_graph.hpp, make_mesh_context, SFX_PLUGIN_LIBRARY's
//    body receives library_version; descriptor plugins (ShapeDescriptor).
#define SFX_PLUGIN_API_VERSION 3u

#define SFX_DETAIL_STR2(x) #x
#define SFX_DETAIL_STR(x) SFX_DETAIL_STR2(x)

// Objects and exceptions cross the plugin boundary as C++ types, so the plugin must be built
// by the same compiler family/major, standard library and Boost as the framework.
#if defined(__clang__)
#define SFX_DETAIL_COMPILER "clang-" SFX_DETAIL_STR(__clang_major__)
#elif defined(__GNUC__)
#define SFX_DETAIL_COMPILER "gcc-" SFX_DETAIL_STR(__GNUC__)
#else
#define SFX_DETAIL_COMPILER "unknown"
#endif

#if defined(_GLIBCXX_RELEASE)
#define SFX_DETAIL_STDLIB \
  "libstdc++-" SFX_DETAIL_STR(_GLIBCXX_RELEASE) "-cxx11abi" SFX_DETAIL_STR(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define SFX_DETAIL_STDLIB "libc++-" SFX_DETAIL_STR(_LIBCPP_VERSION)
#else
#define SFX_DETAIL_STDLIB "unknown-stdlib"
#endif

#define SFX_ABI_TAG SFX_DETAIL_COMPILER ";" SFX_DETAIL_STDLIB ";boost-" BOOST_LIB_VERSION
