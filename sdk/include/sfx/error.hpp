// One exception family for everything sfx reports. Messages name the file, the key or element,
// what was expected and what was found; `main` prints what() and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace sfx {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Experiment file / command line: unknown key, wrong type, out of range (exit status 2).
class ConfigError : public Error {
 public:
  using Error::Error;
};

// Plugin loading, registration, or a plugin misbehaving at run time.
class PluginError : public Error {
 public:
  using Error::Error;
};

// A mesh that cannot be read or is not a valid closed 2-manifold.
class MeshError : public Error {
 public:
  using Error::Error;
};

// Input data other than meshes: class files, diagram files, cache entries.
class DataError : public Error {
 public:
  using Error::Error;
};

}  // namespace sfx
