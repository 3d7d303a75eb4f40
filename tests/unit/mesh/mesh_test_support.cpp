#include "mesh_test_support.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <boost/iostreams/copy.hpp>
#include <boost/iostreams/device/array.hpp>
#include <boost/iostreams/device/back_inserter.hpp>
#include <boost/iostreams/filter/gzip.hpp>
#include <boost/iostreams/filtering_stream.hpp>

namespace sfx_test {

std::string write_gz(const TempDir& dir, const std::string& name, const std::string& content) {
  return dir.write(name, gzip(content));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string gzip(const std::string& content) {
  namespace io = boost::iostreams;
  std::string out;
  io::filtering_istream in;
  in.push(io::gzip_compressor());
  in.push(io::array_source(content.data(), content.size()));
  io::copy(in, io::back_inserter(out));
  return out;
}

sfx::TriangleMesh tetrahedron() {
  sfx::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

sfx::TriangleMesh cube() {
  sfx::TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

namespace {
std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
void put_u32(std::string& s, std::uint32_t v, bool big = false) {
  for (int b = 0; b < 4; ++b) s.push_back(static_cast<char>((v >> (8 * (big ? 3 - b : b))) & 0xff));
}
void put_f32(std::string& s, float f, bool big = false) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  put_u32(s, bits, big);
}
void put_f64(std::string& s, double d, bool big) {
  std::uint64_t bits;
  std::memcpy(&bits, &d, 8);
  for (int b = 0; b < 8; ++b) s.push_back(static_cast<char>((bits >> (8 * (big ? 7 - b : b))) & 0xff));
}
}  // namespace

std::string to_off(const sfx::TriangleMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.triangles.size()) + " 0\n";
  for (const auto& p : m.vertices) s += num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
  for (const auto& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

std::string to_obj(const sfx::TriangleMesh& m) {
  std::string s = "# test\no shape\n";
  for (const auto& p : m.vertices) s += "v " + num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
  for (const auto& t : m.triangles)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  return s;
}

std::string to_ascii_stl(const sfx::TriangleMesh& m) {
  std::string s = "solid test\n";
  for (const auto& t : m.triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (auto v : t) {
      const auto& p = m.vertices[v];
      s += "      vertex " + num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

std::string to_binary_stl(const sfx::TriangleMesh& m) {
  std::string s(80, ' ');
  s.replace(0, 5, "solid");  // legal and a classic trap for readers that sniff the first word
  put_u32(s, static_cast<std::uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles) {
    for (int i = 0; i < 3; ++i) put_f32(s, 0.0f);
    for (auto v : t) {
      const auto& p = m.vertices[v];
      put_f32(s, float(p.x));
      put_f32(s, float(p.y));
      put_f32(s, float(p.z));
    }
    s += std::string(2, '\0');
  }
  return s;
}

std::string to_ascii_ply(const sfx::TriangleMesh& m) { return to_ascii_ply(m, "float"); }

std::string to_ascii_ply(const sfx::TriangleMesh& m, const std::string& type) {
  std::string s = "ply\nformat ascii 1.0\ncomment test\nelement vertex " + std::to_string(m.vertices.size()) +
                  "\nproperty " + type + " x\nproperty " + type + " y\nproperty " + type + " z\nelement face " +
                  std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.vertices) s += num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
  for (const auto& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

std::string ply_binary_value(double v, const std::string& type, bool big) {
  std::string s;
  if (type == "double") {
    put_f64(s, v, big);
  } else if (type == "float") {
    put_f32(s, static_cast<float>(v), big);
  } else {
    const int size = type == "char" || type == "uchar" ? 1 : type == "short" || type == "ushort" ? 2 : 4;
    const auto bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(v));  // two's complement
    for (int b = 0; b < size; ++b) s.push_back(static_cast<char>((bits >> (8 * (big ? size - 1 - b : b))) & 0xff));
  }
  return s;
}

std::string to_binary_ply(const sfx::TriangleMesh& m, bool big) { return to_binary_ply(m, big, "double"); }

std::string to_binary_ply(const sfx::TriangleMesh& m, bool big, const std::string& type) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex " + std::to_string(m.vertices.size()) + "\nproperty " + type + " x\nproperty " +
                  type + " y\nproperty " + type + " z\nelement face " + std::to_string(m.triangles.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.vertices)
    s += ply_binary_value(p.x, type, big) + ply_binary_value(p.y, type, big) + ply_binary_value(p.z, type, big);
  for (const auto& t : m.triangles) {
    s.push_back(3);
    for (auto v : t) put_u32(s, v, big);
  }
  return s;
}

std::vector<DatasetEntry> dataset_stats() {
  std::ifstream in(std::string(SFX_DATASET_DIR) + "/stats.csv");
  if (!in) throw std::runtime_error(std::string("cannot read ") + SFX_DATASET_DIR + "/stats.csv");
  std::vector<DatasetEntry> out;
  std::string line;
  std::getline(in, line);  // header: file,class,vertices,faces,edges,components,euler,genus,closed,oriented
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() < 8) throw std::runtime_error("bad stats.csv line: " + line);
    DatasetEntry e;
    e.file = f[0];
    e.cls = f[1];
    e.vertices = std::stoul(f[2]);
    e.faces = std::stoul(f[3]);
    e.edges = std::stoul(f[4]);
    e.genus = std::stoi(f[7]);
    out.push_back(e);
  }
  return out;
}

std::string dataset_path(const DatasetEntry& e) { return std::string(SFX_DATASET_DIR) + "/" + e.file; }

double max_norm(const sfx::TriangleMesh& mesh) {
  double r = 0;
  for (const auto& p : mesh.vertices) r = std::max(r, sfx::norm(p));
  return r;
}

}  // namespace sfx_test
