// read_point_cloud: oriented point clouds for `from-points`. XYZ/PWN text (six numbers per line),
// parsed strictly here, and PLY (ascii or binary, a vertex element with x y z nx ny nz, no faces),
// through the mesh reader's PLY parser: every error names the file and the line (text) or the
// point and byte (binary).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sfx/error.hpp>
#include <sfx/preprocess/preprocess.hpp>
#include <sstream>

#include "mesh/readers.hpp"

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

}  // namespace

PolygonSoup read_point_cloud(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".gz") throw MeshError(path + ": compressed point clouds are not supported; decompress the file first");
  if (ext != ".xyz" && ext != ".pwn" && ext != ".ply")
    throw MeshError(path + ": unknown point cloud format " +
                    (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                    "; supported: .xyz, .pwn (x y z nx ny nz per line) and .ply with vertex normals");
  const std::string content = read_all(path);
  return ext == ".ply" ? detail::parse_ply(content, path, {}, detail::PlyRead::oriented_points)
                       : parse_xyz(content, path);
}

}  // namespace sfx
