// A scratch folder per test: fresh under the system temp dir, removed with its content.
#pragma once

#include <string>

namespace sfx::testing {

class TempDir {
 public:
  // `tag` names the folder (sfx-<tag>-<pid>-<n>) so a leftover tells which test made it.
  explicit TempDir(const std::string& tag = "test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return dir_; }
  std::string file(const std::string& name) const;  // path of `name` inside the folder
  // Writes `bytes` to `name` inside the folder (throws std::runtime_error on failure); returns its path.
  std::string write(const std::string& name, const std::string& bytes) const;

 private:
  std::string dir_;
};

// The whole file as bytes; throws std::runtime_error when it cannot be read.
std::string read_bytes(const std::string& path);

}  // namespace sfx::testing
