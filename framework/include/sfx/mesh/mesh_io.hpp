// Reading, validating, normalizing and writing meshes.
//
// Formats (chosen by extension, case-insensitive; a trailing ".gz" means gzip, which is also
// recognised by its magic bytes): .off, .obj, .ply, .stl, each read by sfx's own strict parser
// (OpenMesh's readers accept truncated or garbled files, silently drop faces, read coordinates as
// float, and can loop for billions of iterations on a bad header count). PLY (ascii and binary of
// either byte order) keeps each coordinate's declared precision: float widened, double exact.
//
// The pipeline is: read_polygon_soup (syntax only) -> validate_mesh (every semantic problem, each
// with a count and the first offending elements) -> triangulate -> normalize.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sfx/geometry.hpp>
#include <sfx/mesh.hpp>

namespace sfx {

struct MeshLoadOptions {
  bool triangulate = true;       // polygons are triangulated; when false they are refused
  std::size_t max_faces = 0;     // refuse meshes with more triangles than this; 0 = no limit
  bool normalize = true;         // translate/scale into the unit sphere (see normalize())
  bool repair_zero_area = true;  // remove zero-area "caps" by an edge flip (see flip_zero_area_caps())
};

// The faces exactly as the file states them (indices 0-based, not checked against the vertex count).
struct PolygonSoup {
  std::vector<Vec3> vertices;
  std::vector<std::vector<VertexId>> faces;
  std::string source;                     // file name, for messages
  std::vector<std::size_t> vertex_lines;  // 1-based line of each vertex when the format has lines, else empty
  std::vector<std::size_t> face_lines;    // 1-based line of each face when the format has lines, else empty
  std::vector<Vec3> normals;              // per-vertex normals (point clouds), else empty
};

// Reads a file (optionally gzip-compressed) into a polygon soup. Throws MeshError naming the file
// and the line/element for unreadable files, unknown formats, empty or truncated files, header
// counts that do not match the body, and garbage tokens.
PolygonSoup read_polygon_soup(const std::string& path);

// The same, refusing while it reads what build_mesh() would refuse for `options.max_faces`: more
// faces than that, or more vertices than that many triangles can use. A header count or a
// decompression bomb then cannot make the reader allocate for a mesh that is refused anyway.
PolygonSoup read_polygon_soup(const std::string& path, const MeshLoadOptions& options);

// The same from decompressed content in memory; `format` is "off", "obj", "ply" or "stl".
PolygonSoup read_polygon_soup_from_memory(const std::string& content, const std::string& format,
                                          const std::string& source);

struct MeshProblem {
  std::string kind;    // "empty", "non-finite-coordinates", "out-of-range-indices", "degenerate-faces"
                       // (repeated index, < 3 vertices), "zero-area-faces", "non-triangle-faces",
                       // "boundary-edges", "non-manifold-edges",
                       // "non-manifold-vertices", "inconsistent-orientation", "unreferenced-vertices",
                       // "components"
  std::size_t count;   // how many offending elements (components: how many components)
  std::string detail;  // what is wrong, the first offending elements, and what to do
};

struct MeshValidation {
  std::vector<MeshProblem> problems;
  bool ok() const { return problems.empty(); }
  bool has(const std::string& kind) const;
  // "<source>: <detail>" for one problem; "<source>: N problems:\n  1. ...\n  2. ..." for several.
  std::string message(const std::string& source) const;
};

// Checks that the soup is one closed, consistently oriented 2-manifold without degenerate
// faces, non-finite coordinates or unused vertices. Polygons with more than three vertices are a
// problem only when options.triangulate is false. Runs in O(n log n).
MeshValidation validate_mesh(const PolygonSoup& soup, const MeshLoadOptions& options = {});
// The same checks on an already triangulated mesh (e.g. one built in code).
MeshValidation validate_mesh(const TriangleMesh& mesh);

// Splits every polygon into triangles (ear clipping in the polygon's best-fit plane, so that
// non-convex planar polygons stay inside their outline). Triangles are copied unchanged.
TriangleMesh triangulate(const PolygonSoup& soup);

// Removes zero-area triangles whose middle vertex lies on their longest edge ("caps", e.g. left
// by T-junction repair) by flipping that edge with the neighbouring triangle. The surface, the
// vertex count and the face count are unchanged. Caps that cannot be flipped (the new edge exists
// already or the new triangles would be degenerate too) and needles (coincident vertices) stay.
// Returns the number of flips. Expects a consistently oriented 2-manifold.
std::size_t flip_zero_area_caps(TriangleMesh& mesh);

// Validates, triangulates, repairs zero-area caps if options.repair_zero_area, orients outward (a closed mesh whose
// faces all point inward is flipped, since TriangleMesh promises counter-clockwise seen from outside) and, if
// options.normalize, normalizes. Throws MeshError listing every problem.
TriangleMesh build_mesh(const PolygonSoup& soup, const MeshLoadOptions& options = {});

// Throws MeshError naming `name` when `triangles` exceeds `max_faces` (0: no limit): the
// dataset.max_faces check of build_mesh, also applied to cached models by `sfx run`.
void check_face_limit(const std::string& name, std::size_t triangles, std::size_t max_faces);

// read_polygon_soup + build_mesh.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

// Translates and scales the mesh so that its minimal enclosing sphere becomes the unit sphere
// centred at the origin (the farthest vertex ends at distance 1 up to rounding). Composes with a
// previous normalization: mesh.normalization always maps the ORIGINAL coordinates, and is returned.
// Throws MeshError if the mesh has no vertices or all vertices coincide.
Normalization normalize(TriangleMesh& mesh);

// Writes by extension: .off, .obj or .ply (ASCII, double coordinates), 17 significant digits so
// that reading the file back gives the same doubles.
void write_mesh(const TriangleMesh& mesh, const std::string& path);

// An ASCII PLY with one RGB colour per face (face_colors.size() must equal the face count).
void write_ply(const TriangleMesh& mesh, const std::vector<std::array<std::uint8_t, 3>>& face_colors,
               const std::string& path);

// XXH3-128 of the file's content after gzip decompression, as 32 hex digits (what xxh128sum
// prints for the decompressed file). For cache keys: a.off and a.off.gz of the same content hash equal.
std::string file_content_hash(const std::string& path);

}  // namespace sfx
