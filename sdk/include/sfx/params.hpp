// Parameters a plugin declares (its schema) and receives (typed, already checked by the framework
// against the schema: plugins never see YAML).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sfx {

enum class ParamType { integer, real, boolean, string, choice };

const char* to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string>;

struct ParamSpec {
  std::string name;  // snake_case
  ParamType type = ParamType::real;
  ParamValue default_value;
  std::optional<double> min, max;    // inclusive bounds, integer and real only
  std::vector<std::string> choices;  // choice only
  std::string doc;

  static ParamSpec integer(std::string name, std::int64_t default_value, std::optional<double> min,
                           std::optional<double> max, std::string doc);
  static ParamSpec real(std::string name, double default_value, std::optional<double> min, std::optional<double> max,
                        std::string doc);
  static ParamSpec boolean(std::string name, bool default_value, std::string doc);
  static ParamSpec string(std::string name, std::string default_value, std::string doc);
  static ParamSpec choice(std::string name, std::string default_value, std::vector<std::string> choices,
                          std::string doc);
};

// Values for every parameter of a schema (defaults filled in). Lookups of an undeclared name or
// with the wrong type throw PluginError: that is a bug in the plugin, not in the user's file.
class Params {
 public:
  Params() = default;

  void set(const std::string& name, ParamValue value);
  bool has(const std::string& name) const;

  std::int64_t get_int(const std::string& name) const;
  double get_real(const std::string& name) const;  // accepts integer values too
  bool get_bool(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;  // string and choice

  const std::map<std::string, ParamValue>& values() const { return values_; }

  // Stable text form "a=1;b=0.5;c=heat" (sorted by name, reals in shortest round-trip form):
  // part of every cache key.
  std::string canonical() const;

 private:
  std::map<std::string, ParamValue> values_;
};

// The schema's defaults as Params.
Params default_params(const std::vector<ParamSpec>& schema);

// Text form of one value, as a user would write it in YAML.
std::string format_param_value(const ParamValue& value);

// The declared range as "[min, max]"; a missing bound is an open end: "[0, inf)", "(-inf, 1]".
std::string format_param_range(const ParamSpec& spec);

}  // namespace sfx
