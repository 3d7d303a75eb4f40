// The boolean spellings experiment files accept, for framework keys and plugin parameters alike.
#pragma once

#include <string>

namespace sfx::detail {

// YAML's boolean spellings (1.1, as yaml-cpp reads them): true/yes/on and false/no/off, each
// lower-case, capitalized or upper-case. Used for framework keys and plugin parameters alike.
inline bool parse_yaml_bool(const std::string& s, bool& value) {
  static const char* const kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* const kFalse[] = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  for (const char* t : kTrue)
    if (s == t) return value = true, true;
  for (const char* f : kFalse)
    if (s == f) return value = false, true;
  return false;
}

}  // namespace sfx::detail
