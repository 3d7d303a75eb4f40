// read_point_cloud: oriented point clouds for `from-points`. XYZ/PWN text (six numbers per line)
// and PLY (ascii or binary, a vertex element with x y z nx ny nz, no faces), parsed strictly
// here: every error names the file and the line (text) or the point (binary).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sfx/error.hpp>
#include <sfx/preprocess.hpp>
#include <sstream>

namespace sfx {
namespace {

std::string read_all(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw MeshError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open the file");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

bool parse_double(const std::string& token, double& out) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

PolygonSoup parse_xyz(const std::string& content, const std::string& path) {
  PolygonSoup soup;
  soup.source = path;
  std::size_t line_no = 0, pos = 0;
  while (pos < content.size()) {
    std::size_t end = content.find('\n', pos);
    if (end == std::string::npos) end = content.size();
    std::string line = content.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> tokens = split(line);
    if (tokens.empty()) continue;
    if (tokens.size() != 6)
      throw MeshError(path + ":" + std::to_string(line_no) + ": expected 6 numbers (x y z nx ny nz), found " +
                      std::to_string(tokens.size()) + " fields" +
                      (tokens.size() == 3 ? "; the points need normals for Poisson reconstruction" : ""));
    double v[6];
    for (int i = 0; i < 6; ++i)
      if (!parse_double(tokens[static_cast<std::size_t>(i)], v[i]))
        throw MeshError(path + ":" + std::to_string(line_no) + ": field " + std::to_string(i + 1) + " '" +
                        tokens[static_cast<std::size_t>(i)] + "' is not a finite number");
    soup.vertices.push_back({v[0], v[1], v[2]});
    soup.normals.push_back({v[3], v[4], v[5]});
    soup.vertex_lines.push_back(line_no);
  }
  if (soup.vertices.empty()) throw MeshError(path + ": no points (the file is empty or only comments)");
  return soup;
}

struct PlyProperty {
  std::string name, type;
};

std::size_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double read_binary(const char* p, const std::string& t, bool swap) {
  char b[8];
  const std::size_t n = type_size(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  auto as = [&](auto value) {
    std::memcpy(&value, b, sizeof value);
    return static_cast<double>(value);
  };
  if (t == "char" || t == "int8") return as(std::int8_t{});
  if (t == "uchar" || t == "uint8") return as(std::uint8_t{});
  if (t == "short" || t == "int16") return as(std::int16_t{});
  if (t == "ushort" || t == "uint16") return as(std::uint16_t{});
  if (t == "int" || t == "int32") return as(std::int32_t{});
  if (t == "uint" || t == "uint32") return as(std::uint32_t{});
  if (t == "float" || t == "float32") return as(float{});
  return as(double{});
}

PolygonSoup parse_ply(const std::string& content, const std::string& path) {
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&]() -> std::string {
    if (pos >= content.size()) throw MeshError(path + ": the PLY header ends before end_header");
    std::size_t end = content.find('\n', pos);
    if (end == std::string::npos) end = content.size();
    std::string line = content.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    ++line_no;
    return line;
  };
  if (next_line() != "ply") throw MeshError(path + ":1: not a PLY file (the first line is not 'ply')");
  std::string format;
  std::size_t vertex_count = 0;
  bool in_vertex = false, seen_vertex = false;
  std::vector<PlyProperty> props;
  for (;;) {
    const std::string line = next_line();
    const std::vector<std::string> t = split(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() < 2) throw MeshError(where + "format line without a format");
      format = t[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw MeshError(where + "unknown PLY format '" + format + "'");
    } else if (t[0] == "element") {
      std::size_t count = 0;
      if (t.size() != 3 || std::from_chars(t[2].data(), t[2].data() + t[2].size(), count).ec != std::errc())
        throw MeshError(where + "expected 'element NAME COUNT'");
      in_vertex = t[1] == "vertex";
      if (in_vertex) {
        vertex_count = count;
        seen_vertex = true;
      } else if (count != 0) {
        throw MeshError(where + "element '" + t[1] + "' with " + std::to_string(count) +
                        " entries: a point cloud "
                        "has only vertices (a PLY with faces is a mesh: load it without `from-points`)");
      }
    } else if (t[0] == "property") {
      if (!in_vertex) continue;  // properties of an empty element
      if (t.size() == 3 && type_size(t[1]) != 0) {
        props.push_back({t[2], t[1]});
      } else {
        throw MeshError(where + "unsupported vertex property '" + line + "' (scalar char..double only)");
      }
    } else {
      throw MeshError(where + "unexpected header line '" + line + "'");
    }
  }
  if (format.empty()) throw MeshError(path + ": the PLY header has no format line");
  if (!seen_vertex || vertex_count == 0) throw MeshError(path + ": the PLY file has no vertices");
  int column[6];
  const char* names[6] = {"x", "y", "z", "nx", "ny", "nz"};
  for (int i = 0; i < 6; ++i) {
    const auto it = std::find_if(props.begin(), props.end(), [&](const PlyProperty& p) { return p.name == names[i]; });
    if (it == props.end())
      throw MeshError(path + ": the PLY vertices have no '" + names[i] +
                      "' property; a point cloud for `from-points` needs x y z nx ny nz");
    column[i] = static_cast<int>(it - props.begin());
  }
  PolygonSoup soup;
  soup.source = path;
  soup.vertices.resize(vertex_count);
  soup.normals.resize(vertex_count);
  std::vector<double> row(props.size());
  auto store = [&](std::size_t i) {
    soup.vertices[i] = {row[static_cast<std::size_t>(column[0])], row[static_cast<std::size_t>(column[1])],
                        row[static_cast<std::size_t>(column[2])]};
    soup.normals[i] = {row[static_cast<std::size_t>(column[3])], row[static_cast<std::size_t>(column[4])],
                       row[static_cast<std::size_t>(column[5])]};
  };
  if (format == "ascii") {
    soup.vertex_lines.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
      if (pos >= content.size())
        throw MeshError(path + ": the file ends after " + std::to_string(i) + " of " + std::to_string(vertex_count) +
                        " vertices");
      const std::string line = next_line();
      const std::vector<std::string> t = split(line);
      const std::string where = path + ":" + std::to_string(line_no) + ": ";
      if (t.size() != props.size())
        throw MeshError(where + "expected " + std::to_string(props.size()) + " values, found " +
                        std::to_string(t.size()));
      for (std::size_t k = 0; k < t.size(); ++k)
        if (!parse_double(t[k], row[k]))
          throw MeshError(where + "value " + std::to_string(k + 1) + " '" + t[k] + "' is not a finite number");
      store(i);
      soup.vertex_lines[i] = line_no;
    }
  } else {
    std::size_t stride = 0;
    for (const auto& p : props) stride += type_size(p.type);
    if (content.size() - std::min(pos, content.size()) < stride * vertex_count)
      throw MeshError(path + ": binary data for " + std::to_string(vertex_count) + " vertices needs " +
                      std::to_string(stride * vertex_count) + " bytes, the file has " +
                      std::to_string(content.size() - std::min(pos, content.size())));
    const bool little = [] {
      const std::uint16_t one = 1;
      unsigned char b;
      std::memcpy(&b, &one, 1);
      return b == 1;
    }();
    const bool swap = (format == "binary_little_endian") != little;
    const char* p = content.data() + pos;
    for (std::size_t i = 0; i < vertex_count; ++i) {
      for (std::size_t k = 0; k < props.size(); ++k) {
        row[k] = read_binary(p, props[k].type, swap);
        p += type_size(props[k].type);
        if (!std::isfinite(row[k]))
          throw MeshError(path + ": vertex " + std::to_string(i) + " property '" + props[k].name +
                          "' is not a finite number");
      }
      store(i);
    }
  }
  return soup;
}

}  // namespace

PolygonSoup read_point_cloud(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".gz") throw MeshError(path + ": compressed point clouds are not supported; decompress the file first");
  if (ext != ".xyz" && ext != ".pwn" && ext != ".ply")
    throw MeshError(path + ": unknown point cloud format " +
                    (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                    "; supported: .xyz, .pwn (x y z nx ny nz per line) and .ply with vertex normals");
  const std::string content = read_all(path);
  return ext == ".ply" ? parse_ply(content, path) : parse_xyz(content, path);
}

}  // namespace sfx
