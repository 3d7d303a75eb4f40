#include <sfx/params.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

#include <sfx/error.hpp>

namespace sfx {

const char* to_string(ParamType type) {
  switch (type) {
    // The names of the ParamSpec factories, so that `sfx plugins` and errors speak the SDK's words.
    case ParamType::integer:
      return "integer";
    case ParamType::real:
      return "real";
    case ParamType::boolean:
      return "boolean";
    case ParamType::string:
      return "string";
    case ParamType::choice:
      return "choice";
  }
  return "?";
}

ParamSpec ParamSpec::integer(std::string name, std::int64_t def, std::optional<double> min, std::optional<double> max,
                             std::string doc) {
  return {std::move(name), ParamType::integer, def, min, max, {}, std::move(doc)};
}
ParamSpec ParamSpec::real(std::string name, double def, std::optional<double> min, std::optional<double> max,
                          std::string doc) {
  return {std::move(name), ParamType::real, def, min, max, {}, std::move(doc)};
}
ParamSpec ParamSpec::boolean(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::boolean, def, {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::string(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamType::string, std::move(def), {}, {}, {}, std::move(doc)};
}
ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  return {std::move(name), ParamType::choice, std::move(def), {}, {}, std::move(choices), std::move(doc)};
}

void Params::set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }

bool Params::has(const std::string& name) const { return values_.count(name) != 0; }

namespace {
const ParamValue& lookup(const std::map<std::string, ParamValue>& values, const std::string& name) {
  auto it = values.find(name);
  if (it == values.end())
    throw PluginError("plugin asked for parameter '" + name + "', which its schema does not declare");
  return it->second;
}
[[noreturn]] void wrong_type(const std::string& name, const char* accessor, const ParamValue& value) {
  const char* stored = std::holds_alternative<std::int64_t>(value) ? "an integer"
                       : std::holds_alternative<double>(value)     ? "a real"
                       : std::holds_alternative<bool>(value)       ? "a boolean"
                                                                   : "a string (string or choice)";
  throw PluginError("plugin read parameter '" + name + "' with " + accessor + "(), but its schema declares " + stored +
                    "; use the accessor of the declared type");
}
}  // namespace

std::int64_t Params::get_int(const std::string& name) const {
  const auto& v = lookup(values_, name);
  if (auto p = std::get_if<std::int64_t>(&v)) return *p;
  wrong_type(name, "get_int", v);
}

double Params::get_real(const std::string& name) const {
  const auto& v = lookup(values_, name);
  if (auto p = std::get_if<double>(&v)) return *p;
  if (auto p = std::get_if<std::int64_t>(&v)) return static_cast<double>(*p);
  wrong_type(name, "get_real", v);
}

bool Params::get_bool(const std::string& name) const {
  const auto& v = lookup(values_, name);
  if (auto p = std::get_if<bool>(&v)) return *p;
  wrong_type(name, "get_bool", v);
}

const std::string& Params::get_string(const std::string& name) const {
  const auto& v = lookup(values_, name);
  if (auto p = std::get_if<std::string>(&v)) return *p;
  wrong_type(name, "get_string", v);
}

std::string format_param_range(const ParamSpec& spec) {
  // An unbounded side is open: "[0, inf)" says that inf itself is not a value (reals are finite).
  return (spec.min ? "[" + format_param_value(*spec.min) : std::string("(-inf")) + ", " +
         (spec.max ? format_param_value(*spec.max) + "]" : std::string("inf)"));
}

std::string format_param_value(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      if (std::isnan(d)) return ".nan";
      if (std::isinf(d)) return d > 0 ? ".inf" : "-.inf";
      char buf[64];
      auto res = std::to_chars(buf, buf + sizeof buf, d);  // shortest round-trip form
      return std::string(buf, res.ptr);
    }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, value);
}

std::string Params::canonical() const {
  std::string out;
  for (const auto& [name, value] : values_) {
    if (!out.empty()) out += ';';
    out += name;
    out += '=';
    out += format_param_value(value);
  }
  return out;
}

Params default_params(const std::vector<ParamSpec>& schema) {
  Params p;
  for (const auto& spec : schema) p.set(spec.name, spec.default_value);
  return p;
}

}  // namespace sfx
