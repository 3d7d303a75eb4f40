// Size function files: the form is told by the content (binary magic, else text); writes are
// atomic. Kept apart from the codec (diagram_io.cpp), which stays free of file-system code.
#include <fstream>
#include <iterator>

#include <boost/filesystem.hpp>

#include <sfx/error.hpp>
#include <sfx/persistence/diagram_io.hpp>

#include <sfx/core/files.hpp>

namespace sfx {

SizeFunction read_size_function_file(const std::string& path, std::optional<DescriptorEncoding>* encoding) {
  boost::system::error_code ec;
  if (boost::filesystem::is_directory(path, ec)) throw DataError(path + ": is a folder, not a size function file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the size function file");
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  if (in.bad()) throw DataError(path + ": read error");
  if (bytes.empty()) throw DataError(path + ": empty file (expected a diagram text or an .sfxd descriptor)");
  if (encoding) encoding->reset();
  if (!is_binary_descriptor(bytes)) return parse_diagram_text(bytes, path);
  try {
    DescriptorEncoding found = DescriptorEncoding::exact;
    SizeFunction sf = decode_size_function(bytes, &found);
    if (encoding) *encoding = found;
    return sf;
  } catch (const Error& e) {  // DataError, or canonicalize's merged-multiplicity overflow
    throw DataError(path + ": " + e.what());
  }
}

void write_size_function_text_file(const std::string& path, const SizeFunction& sf) {
  write_file_atomic(path, to_diagram_text(sf));
}

void write_size_function_file(const std::string& path, const SizeFunction& sf, DescriptorEncoding encoding) {
  write_file_atomic(path, encode_size_function(sf, encoding));
}

}  // namespace sfx
