// Shared helpers for the mesh tests: scratch files, small analytic meshes, the dataset's stats.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <sfx/mesh.hpp>

#include "support/temp_dir.hpp"

namespace sfx_test {

using sfx::testing::TempDir;

// Writes gzip-compressed `content` to `name` in `dir`; returns its path.
std::string write_gz(const TempDir& dir, const std::string& name, const std::string& content);

std::string read_text(const std::string& path);
std::string gzip(const std::string& content);

// Closed, outward-oriented analytic shapes.
sfx::TriangleMesh tetrahedron();  // corner tetrahedron (0,0,0),(1,0,0),(0,1,0),(0,0,1)
sfx::TriangleMesh cube();         // [0,1]^3, 12 triangles

std::string to_off(const sfx::TriangleMesh& mesh);
std::string to_obj(const sfx::TriangleMesh& mesh);
std::string to_ascii_stl(const sfx::TriangleMesh& mesh);
std::string to_binary_stl(const sfx::TriangleMesh& mesh);
// PLY with float coordinates (ascii, 17 digits) or double ones (binary), or with `type` (any PLY
// scalar type name) for both.
std::string to_ascii_ply(const sfx::TriangleMesh& mesh);
std::string to_ascii_ply(const sfx::TriangleMesh& mesh, const std::string& type);
std::string to_binary_ply(const sfx::TriangleMesh& mesh, bool big_endian);
std::string to_binary_ply(const sfx::TriangleMesh& mesh, bool big_endian, const std::string& type);
// `v` as the PLY scalar `type` ("char" ... "double") in the byte order asked for.
std::string ply_binary_value(double v, const std::string& type, bool big_endian);

struct DatasetEntry {
  std::string file;  // relative to the dataset dir, e.g. meshes/1.off.gz
  std::string cls;
  std::size_t vertices = 0, faces = 0, edges = 0;
  int genus = 0;
};
std::vector<DatasetEntry> dataset_stats();  // from SFX_DATASET_DIR/stats.csv
std::string dataset_path(const DatasetEntry& e);

double max_norm(const sfx::TriangleMesh& mesh);

}  // namespace sfx_test
