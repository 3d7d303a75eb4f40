#include <sfx/core/files.hpp>

#include <unistd.h>

#include <fstream>
#include <vector>

#include <boost/filesystem.hpp>

#include <sfx/error.hpp>

namespace sfx {

namespace fs = boost::filesystem;

namespace {

// True when `path` already holds exactly `content`.
bool holds(const std::string& path, const std::string& content) {
  boost::system::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size != content.size()) return false;
  std::ifstream in(path, std::ios::binary);
  std::string existing(content.size(), '\0');
  return in.read(existing.data(), static_cast<std::streamsize>(existing.size())) && existing == content;
}

}  // namespace

namespace {

// What a symbolic link at `path` points to, through every hop (the link itself is kept, and the
// file it names is replaced); `path` when it is not a link.
fs::path link_target(const std::string& path) {
  fs::path p = path;
  for (int hop = 0; hop < 40; ++hop) {
    boost::system::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) return p;
    fs::path next = fs::read_symlink(p, ec);
    if (ec) return p;
    if (next.is_relative()) next = p.parent_path() / next;
    p = next;
  }
  throw Error(path + ": too many levels of symbolic links");
}

}  // namespace

void write_file_atomic(const std::string& requested, const std::string& content) {
  boost::system::error_code status_ec;
  const fs::file_status status = fs::status(requested, status_ec);  // follows links
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_directory(status)) throw Error(requested + ": is a folder; give a file name");
    // A device, FIFO or socket (e.g. /dev/stdout) cannot be replaced by a rename: write into it.
    std::ofstream out(requested, std::ios::binary);
    if (!out) throw Error(requested + ": cannot write");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw Error(requested + ": write failed (device full or closed?)");
    return;
  }
  const std::string path = link_target(requested).string();
  // A rerun that changed nothing rewrites nothing: reading a small file back is much cheaper than
  // a new inode and a rename, and on a cached sweep the ~20k diagram files were most of the time.
  if (holds(path, content)) return;
  // A bare file name has no parent; Boost 1.74 refuses create_directories("") and (".").
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) fs::create_directories(parent);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(tmp + ": cannot write");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw Error(tmp + ": write failed (disk full?)");
  }
  boost::system::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
}

std::size_t remove_stale_temporaries(const std::string& dir) {
  std::size_t removed = 0;
  boost::system::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  std::vector<fs::path> stale;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto pos = name.rfind(".tmp.");
    if (pos == std::string::npos || pos + 5 >= name.size()) continue;
    if (name.find_first_not_of("0123456789", pos + 5) != std::string::npos) continue;
    if (fs::is_regular_file(it->path(), ec)) stale.push_back(it->path());
  }
  for (const auto& p : stale)
    if (fs::remove(p, ec)) ++removed;
  return removed;
}

}  // namespace sfx
