// libFuzzer target: every mesh reader, then validation and (when valid) the full build.
// The first input byte selects the reader, the rest is the file's content, so one corpus covers
// every format and the fuzzer can carry a finding from one format to another.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <sfx/error.hpp>
#include <sfx/mesh/mesh_io.hpp>

namespace {

constexpr const char* kFormats[] = {"off", "obj", "ply", "stl"};

// Byte 0 % 5: 0..3 the format of an in-memory read; 4 a file read (byte 1 % 4 the format,
// the rest the file as stored, usually gzip): the path sfx run takes, with decompression.
sfx::PolygonSoup read_input(const std::uint8_t* data, std::size_t size) {
  const std::size_t selector = data[0] % 5;
  if (selector < 4)
    return sfx::read_polygon_soup_from_memory(std::string(reinterpret_cast<const char*>(data + 1), size - 1),
                                              kFormats[selector], "fuzz");
  if (size < 2) throw sfx::MeshError("fuzz: too short");
  // One scratch file per format and process, removed at exit.
  struct Scratch {
    std::string base;
    Scratch() {
      const char* tmp = std::getenv("TMPDIR");
      base = std::string(tmp && *tmp ? tmp : "/tmp") + "/sfx-fuzz-mesh-" + std::to_string(::getpid());
    }
    ~Scratch() {
      for (const char* f : kFormats) std::remove((base + "." + f + ".gz").c_str());
    }
  };
  static const Scratch scratch;
  const std::string path = scratch.base + "." + kFormats[data[1] % 4] + ".gz";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 2, 1, size - 2, f);
    std::fclose(f);
  }
  (void)sfx::file_content_hash(path);
  return sfx::read_polygon_soup(path);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  try {
    const sfx::PolygonSoup soup = read_input(data, size);
    sfx::MeshLoadOptions options;
    options.max_faces = 100000;  // the run's own guard (dataset.max_faces); keeps one input fast
    const sfx::MeshValidation check = sfx::validate_mesh(soup, options);
    (void)check.message("fuzz");
    (void)sfx::build_mesh(soup, options);  // refuses invalid soups itself, with the full list
  } catch (const sfx::Error&) {
    // A clear, specific error is the expected outcome for garbage; anything else escapes and
    // libFuzzer reports it (uncaught exception = crash).
  }
  return 0;
}
