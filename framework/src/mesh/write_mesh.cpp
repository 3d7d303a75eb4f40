// Writers: ASCII OFF, OBJ and PLY with round-trip precision, and PLY with face colours.
#include <sfx/mesh/mesh_io.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <sfx/error.hpp>

namespace sfx {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_for_writing(const std::string& path) {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw Error(path + ": cannot open the file for writing (" + std::strerror(errno) + ")");
  return f;
}

void finish(File f, const std::string& path) {
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed)
    throw Error(path + ": writing the file failed (" + std::strerror(errno) + ")");
}

void check_faces(const TriangleMesh& mesh, const std::string& path) {
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (VertexId v : mesh.triangles[f])
      if (v >= mesh.vertices.size())
        throw Error(path + ": cannot write face " + std::to_string(f) + ": it uses vertex " + std::to_string(v) +
                    " but the mesh has " + std::to_string(mesh.vertices.size()) + " vertices");
}

// %.17g: enough significant digits to read back the same double.
void write_vertices(std::FILE* f, const TriangleMesh& mesh, const char* prefix) {
  for (const Vec3& p : mesh.vertices) std::fprintf(f, "%s%.17g %.17g %.17g\n", prefix, p.x, p.y, p.z);
}

void write_ply_impl(const TriangleMesh& mesh, const std::vector<std::array<std::uint8_t, 3>>* colors,
                    const std::string& path) {
  check_faces(mesh, path);
  File f = open_for_writing(path);
  std::fprintf(f.get(), "ply\nformat ascii 1.0\ncomment written by sfx\n");
  std::fprintf(f.get(), "element vertex %zu\nproperty double x\nproperty double y\nproperty double z\n",
               mesh.vertices.size());
  std::fprintf(f.get(), "element face %zu\nproperty list uchar int vertex_indices\n", mesh.triangles.size());
  if (colors) std::fprintf(f.get(), "property uchar red\nproperty uchar green\nproperty uchar blue\n");
  std::fprintf(f.get(), "end_header\n");
  write_vertices(f.get(), mesh, "");
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    if (colors)
      std::fprintf(f.get(), "3 %u %u %u %u %u %u\n", t[0], t[1], t[2], unsigned((*colors)[i][0]),
                   unsigned((*colors)[i][1]), unsigned((*colors)[i][2]));
    else
      std::fprintf(f.get(), "3 %u %u %u\n", t[0], t[1], t[2]);
  }
  finish(std::move(f), path);
}

}  // namespace

void write_mesh(const TriangleMesh& mesh, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return write_ply_impl(mesh, nullptr, path);
  if (ext != ".off" && ext != ".obj")
    throw Error(path + ": cannot write meshes as '" + ext + "'; use .off, .obj or .ply");
  check_faces(mesh, path);
  File f = open_for_writing(path);
  if (ext == ".off") {
    std::fprintf(f.get(), "OFF\n%zu %zu 0\n", mesh.vertices.size(), mesh.triangles.size());
    write_vertices(f.get(), mesh, "");
    for (const Triangle& t : mesh.triangles) std::fprintf(f.get(), "3 %u %u %u\n", t[0], t[1], t[2]);
  } else {
    std::fprintf(f.get(), "# written by sfx\n");
    write_vertices(f.get(), mesh, "v ");
    for (const Triangle& t : mesh.triangles) std::fprintf(f.get(), "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  finish(std::move(f), path);
}

void write_ply(const TriangleMesh& mesh, const std::vector<std::array<std::uint8_t, 3>>& face_colors,
               const std::string& path) {
  if (face_colors.size() != mesh.triangles.size())
    throw Error(path + ": " + std::to_string(face_colors.size()) + " face colours given for " +
                std::to_string(mesh.triangles.size()) + " faces; give exactly one colour per face");
  write_ply_impl(mesh, &face_colors, path);
}

}  // namespace sfx
