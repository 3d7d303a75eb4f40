// File access (plain or gzip), format dispatch, the load pipeline and content hashing.
#include <sfx/mesh/mesh_io.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <zlib.h>

#include <sfx/error.hpp>

#include "core/xxh3.hpp"
#include "readers.hpp"

namespace sfx {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_gzip(const std::string& data) {
  return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f && static_cast<unsigned char>(data[1]) == 0x8b;
}

void require_regular_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MeshError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw MeshError(path + ": not a regular file");
}

std::string read_file(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot open the file (" + std::strerror(errno) + ")");
  std::string data;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) data.resize(static_cast<std::size_t>(size));
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in && !data.empty()) throw MeshError(path + ": reading the file failed (" + std::strerror(errno) + ")");
  return data;
}

// Mesh files deflate 3-5:1 (the 400 SHREC 2007 meshes: 2.4 to 4.7:1); deflate itself reaches ~1032:1. Content
// beyond this ratio (and beyond kBombFloor) is refused before it fills the memory.
constexpr std::size_t kMaxInflateRatio = 64;
constexpr std::size_t kBombFloor = std::size_t(64) << 20;

// zlib directly: about twice as fast as a Boost.Iostreams filter chain on these files.
std::string gunzip(const std::string& data, const std::string& path) {
  auto fail = [&](const std::string& why) -> MeshError {
    return MeshError(path + ": corrupt or truncated gzip data (" + why + ")");
  };
  std::string out;
  // The trailer's ISIZE (size mod 2^32) is a good first guess.
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::size_t n = data.size();
  const std::size_t most = std::max(kBombFloor, n > SIZE_MAX / kMaxInflateRatio ? SIZE_MAX : kMaxInflateRatio * n);
  if (n >= 18) {
    const std::size_t isize = std::size_t(bytes[n - 4]) | std::size_t(bytes[n - 3]) << 8 |
                              std::size_t(bytes[n - 2]) << 16 | std::size_t(bytes[n - 1]) << 24;
    if (isize <= most) out.reserve(isize);
  }
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw fail("zlib initialisation failed");
  z.next_in = const_cast<Bytef*>(reinterpret_cast<const Bytef*>(data.data()));
  std::size_t remaining = n;
  std::size_t produced = 0;
  for (;;) {
    if (produced > most) {
      inflateEnd(&z);
      throw MeshError(path + ": the gzip data inflates to more than " + std::to_string(most) + " bytes, over " +
                      std::to_string(kMaxInflateRatio) + " times its compressed size of " + std::to_string(n) +
                      " bytes; mesh files compress far less, so this is refused as a likely decompression bomb "
                      "(if the mesh is genuine, decompress it first)");
    }
    if (z.avail_in == 0 && remaining > 0) {
      const std::size_t chunk = std::min<std::size_t>(remaining, 1u << 30);
      z.avail_in = static_cast<uInt>(chunk);
      remaining -= chunk;
    }
    if (out.size() - produced < 65536) out.resize(std::max<std::size_t>(out.capacity(), produced + 65536));
    // At most one byte beyond `most`, so that the check above stops the run-away early.
    const std::size_t room = std::min<std::size_t>({out.size() - produced, std::size_t(1) << 30, most + 1 - produced});
    z.next_out = reinterpret_cast<Bytef*>(&out[produced]);
    z.avail_out = static_cast<uInt>(room);
    const int rc = inflate(&z, Z_NO_FLUSH);
    produced += room - z.avail_out;
    if (rc == Z_STREAM_END) {
      // Concatenated gzip members continue; anything else after the data is an error.
      const std::size_t left = z.avail_in + remaining;
      if (left == 0) break;
      if (left >= 2 && z.next_in[0] == 0x1f && z.next_in[1] == 0x8b) {
        inflateReset(&z);
        continue;
      }
      inflateEnd(&z);
      throw fail(std::to_string(left) + " unexpected bytes after the compressed data");
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && remaining == 0) {
      inflateEnd(&z);
      throw fail("the compressed data ends early");
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      const std::string why = z.msg ? z.msg : "zlib error " + std::to_string(rc);
      inflateEnd(&z);
      throw fail(why);
    }
  }
  inflateEnd(&z);
  out.resize(produced);
  return out;
}

// The decompressed content of a file.
std::string read_content(const std::string& path) {
  std::string data = read_file(path);
  return is_gzip(data) ? gunzip(data, path) : data;
}

// "off", "obj", "ply" or "stl" from the file name (".gz" stripped).
std::string format_of(const std::string& path) {
  std::string name = lower(std::filesystem::path(path).filename().string());
  if (ends_with(name, ".gz")) name.resize(name.size() - 3);
  const std::size_t dot = name.rfind('.');
  const std::string ext = dot == std::string::npos ? std::string() : name.substr(dot + 1);
  if (ext == "off" || ext == "obj" || ext == "ply" || ext == "stl") return ext;
  throw MeshError(path + ": unknown mesh format " + (ext.empty() ? std::string("(no extension)") : "'." + ext + "'") +
                  "; supported: .off, .obj, .ply, .stl, each optionally gzip-compressed (e.g. .off.gz)");
}

}  // namespace

namespace {

PolygonSoup parse_content(const std::string& content, const std::string& format, const std::string& source,
                          const detail::ReadLimits& limits) {
  const std::string f = lower(format);
  if (f == "off") return detail::parse_off(content, source, limits);
  if (f == "obj") return detail::parse_obj(content, source, limits);
  if (f == "stl") return detail::parse_stl(content, source, limits);
  if (f == "ply") return detail::parse_ply(content, source, limits);
  throw MeshError(source + ": unknown mesh format '" + format + "'; supported: off, obj, ply, stl");
}

}  // namespace

PolygonSoup read_polygon_soup_from_memory(const std::string& content, const std::string& format,
                                          const std::string& source) {
  return parse_content(content, format, source, {});
}

PolygonSoup read_polygon_soup(const std::string& path) { return read_polygon_soup(path, MeshLoadOptions{}); }

PolygonSoup read_polygon_soup(const std::string& path, const MeshLoadOptions& options) {
  require_regular_file(path);
  const std::string format = format_of(path);
  return parse_content(read_content(path), format, path, detail::read_limits(options));
}

void check_face_limit(const std::string& name, std::size_t triangles, std::size_t max_faces) {
  if (max_faces != 0 && triangles > max_faces)
    throw MeshError(name + ": " + std::to_string(triangles) + " triangles exceed the limit of " +
                    std::to_string(max_faces) +
                    " (dataset.max_faces in an experiment); simplify the mesh or "
                    "raise the limit");
}

TriangleMesh build_mesh(const PolygonSoup& soup, const MeshLoadOptions& options) {
  const std::string name = soup.source.empty() ? std::string("mesh") : soup.source;
  if (options.max_faces != 0) {
    std::size_t triangles = 0;
    for (const auto& f : soup.faces) triangles += f.size() > 2 ? f.size() - 2 : 1;
    check_face_limit(name, triangles, options.max_faces);
  }
  const MeshValidation check = validate_mesh(soup, options);
  // Zero-area caps are the one problem repaired here; everything else is refused with the full list.
  const bool repair = options.repair_zero_area && check.has("zero-area-faces");
  const bool only_repairable = std::all_of(check.problems.begin(), check.problems.end(),
                                           [](const MeshProblem& p) { return p.kind == "zero-area-faces"; });
  if (!check.ok() && !(repair && only_repairable)) throw MeshError(check.message(name));

  TriangleMesh mesh = triangulate(soup);
  const bool triangulated = mesh.triangles.size() != soup.faces.size();
  if (repair) flip_zero_area_caps(mesh);
  if (triangulated || repair) {
    // New diagonals (triangulation, flips) must leave a valid surface, and no zero-area face.
    const MeshValidation after = validate_mesh(mesh);
    if (!after.ok())
      throw MeshError(
          after.message(name + (repair ? " (after flipping zero-area caps)" : " (after triangulating its polygons)")));
  }
  // Closed and consistently oriented: a negative enclosed volume means every face points inward.
  // (At unit scale: the triple products of far larger or smaller coordinates overflow or vanish.)
  std::vector<Vec3> scaled;
  const std::vector<Vec3>& at_unit = detail::at_unit_scale(mesh.vertices, scaled);
  double volume6 = 0;
  for (const Triangle& t : mesh.triangles) volume6 += dot(at_unit[t[0]], cross(at_unit[t[1]], at_unit[t[2]]));
  if (volume6 < 0)
    for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
  if (options.normalize) normalize(mesh);
  return mesh;
}

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  return build_mesh(read_polygon_soup(path, options), options);
}

std::string file_content_hash(const std::string& path) { return detail::xxh3_128_hex(read_content(path)); }

}  // namespace sfx
