// Experiment file parsing and validation (schema v1).
#include <sfx/experiment/experiment.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include <yaml-cpp/yaml.h>
#include <boost/filesystem.hpp>

#include <sfx/core/registry.hpp>
#include <sfx/core/text.hpp>
#include <sfx/retrieval/metrics.hpp>

#include "steps.hpp"
#include "yaml_bool.hpp"

namespace sfx {

namespace fs = boost::filesystem;
using detail::parse_yaml_bool;

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string SkeletonConfig::canonical() const {
  std::ostringstream s;
  s << "levels=";
  if (explicit_levels.empty()) {
    s << levels;
  } else {
    for (std::size_t i = 0; i < explicit_levels.size(); ++i)
      s << (i ? "," : "[") << format_param_value(explicit_levels[i]);
    s << "]";
  }
  s << ";refine=" << (refine ? 1 : 0) << ";max_refinement_rounds=" << max_refinement_rounds;
  return s.str();
}

namespace {

const PluginInstance* find_instance(const std::vector<PluginInstance>& v, const std::string& id) {
  for (const auto& p : v)
    if (p.id == id) return &p;
  return nullptr;
}

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  SourceLocation at(const YAML::Node& n) const {
    const auto m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw ConfigError(at(n).str() + ": " + what);
  }

  // Rejects unknown and duplicate keys; `context` names the section in messages.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& context) const {
    if (!map.IsMap()) fail(map, context + " must be a mapping (key: value lines), found " + kind_of(map));
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(kv.first, "keys of " + context + " must be plain names");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) fail(kv.first, "duplicate key '" + key + "' in " + context);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string msg = "unknown key '" + key + "' in " + context;
        msg += did_you_mean(key, allowed);
        msg += " (valid keys: " + join_alternatives(allowed, ", ") + ")";
        fail(kv.first, msg);
      }
    }
  }

  static std::string kind_of(const YAML::Node& n) {
    if (n.IsMap()) return "a mapping";
    if (n.IsSequence()) return "a list";
    if (n.IsNull()) return "nothing";
    return "'" + n.Scalar() + "'";
  }

  std::string scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a single value, found " + kind_of(n));
    return n.Scalar();
  }

  std::string name(const YAML::Node& n, const std::string& what) const {
    std::string s = scalar(n, what);
    if (s.empty()) fail(n, what + " must not be empty");
    return s;
  }

  long long integer(const YAML::Node& n, const std::string& what, long long min, long long max) const {
    const std::string s = scalar(n, what);
    long long v = 0;
    auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (res.ec == std::errc::result_out_of_range)
      fail(n, what + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " + s);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size())
      fail(n, what + " must be an integer, found '" + s + "'");
    if (v < min || v > max)
      fail(n, what + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " + s);
    return v;
  }

  double real(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    double v = 0;
    auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
      fail(n, what + " must be a finite number, found '" + s + "'");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    bool value = false;
    if (parse_yaml_bool(s, value)) return value;
    fail(n, what + " must be true or false, found '" + s + "'");
  }

  std::vector<std::string> names(const YAML::Node& n, const std::string& what) const {
    std::vector<std::string> out;
    if (n.IsScalar()) {
      out.push_back(name(n, what));
      return out;
    }
    if (!n.IsSequence()) fail(n, what + " must be a name or a list of names, found " + kind_of(n));
    for (const auto& item : n) out.push_back(name(item, what + " entry"));
    return out;
  }

  // Paths in the file are relative to the file's folder.
  std::string path(const YAML::Node& n, const std::string& what, const fs::path& base) const {
    fs::path p = name(n, what);
    if (p.is_relative()) p = base / p;
    return p.lexically_normal().string();
  }

  std::string file_;
};

// `{name: value, ...}` as written, with locations, before any schema check (plugins and steps).
std::vector<RawParam> raw_params(const Parser& P, const YAML::Node& params) {
  std::vector<RawParam> out;
  std::set<std::string> seen;
  for (const auto& pkv : params) {
    RawParam rp;
    rp.name = P.name(pkv.first, "parameter name");
    if (!seen.insert(rp.name).second) P.fail(pkv.first, "duplicate parameter '" + rp.name + "'");
    rp.where = P.at(pkv.second);
    rp.key_where = P.at(pkv.first);
    rp.is_scalar = pkv.second.IsScalar();
    if (rp.is_scalar) {
      rp.text = pkv.second.Scalar();
      rp.quoted = pkv.second.Tag() == "!";
    }
    if (pkv.second.IsNull()) {
      rp.where = P.at(pkv.first);
      rp.is_null = true;
    }
    out.push_back(std::move(rp));
  }
  return out;
}

void parse_instances(const Parser& P, const YAML::Node& section, PluginKind kind, const std::string& key,
                     std::vector<PluginInstance>& out) {
  if (!section.IsMap())
    P.fail(section, "'" + key + "' must map instance names to plugins, found " + Parser::kind_of(section));
  std::set<std::string> seen;
  for (const auto& kv : section) {
    PluginInstance inst;
    inst.kind = kind;
    inst.id = P.name(kv.first, key + " instance name");
    inst.where = P.at(kv.first);
    if (!seen.insert(inst.id).second) P.fail(kv.first, "duplicate " + key + " instance '" + inst.id + "'");
    if (inst.id == "all") P.fail(kv.first, "'all' is reserved (it means every instance); choose another name");
    const YAML::Node& v = kv.second;
    if (v.IsScalar()) {
      inst.plugin = P.name(v, key + "." + inst.id);
      inst.where = P.at(v);
    } else {
      P.check_keys(v, {"plugin", "params"}, key + "." + inst.id);
      if (!v["plugin"]) P.fail(v, key + "." + inst.id + " needs 'plugin: <name>'");
      inst.plugin = P.name(v["plugin"], key + "." + inst.id + ".plugin");
      inst.where = P.at(v["plugin"]);
      if (const auto params = v["params"]) {
        if (!params.IsMap() && !params.IsNull())
          P.fail(params, key + "." + inst.id + ".params must be a mapping of parameter: value");
        if (params.IsMap()) inst.raw_params = raw_params(P, params);
      }
    }
    out.push_back(std::move(inst));
  }
}

std::vector<std::string> expand_ids(const Parser& P, const YAML::Node& n, const std::vector<PluginInstance>& pool,
                                    const std::string& what) {
  std::vector<std::string> ids = P.names(n, what);
  if (ids.size() == 1 && ids[0] == "all") {
    ids.clear();
    for (const auto& p : pool) ids.push_back(p.id);
    if (ids.empty()) P.fail(n, what + ": 'all' but no instances are defined");
    return ids;
  }
  for (const auto& id : ids) {
    if (!find_instance(pool, id)) {
      std::vector<std::string> avail;
      for (const auto& p : pool) avail.push_back(p.id);
      std::string msg = what + ": no instance named '" + id + "'";
      msg += did_you_mean(id, avail);
      msg += avail.empty() ? " (none defined)" : " (defined: " + join_alternatives(avail, ", ") + ")";
      P.fail(n, msg);
    }
  }
  return ids;
}

void add_descriptor(std::vector<Descriptor>& out, Descriptor d) {
  for (const auto& e : out)
    if (e.id() == d.id() && e.kind() == std::string(d.kind())) return;
  out.push_back(std::move(d));
}

// `- name` or `- name: {param: value, ...}` entries, in order.
std::vector<StepConfig> parse_steps(const Parser& P, const YAML::Node& n, const std::string& what) {
  std::vector<StepConfig> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    P.fail(n, what + " must be a list of steps, e.g.\n  " + what.substr(what.rfind('.') + 1) +
                  ":\n    - orient\n    - fill-holes: {max_hole_edges: 200}");
  for (const auto& item : n) {
    StepConfig step;
    step.where = P.at(item);
    YAML::Node params;
    if (item.IsScalar()) {
      step.name = P.name(item, what + " step");
    } else if (item.IsMap() && item.size() == 1) {
      const auto kv = *item.begin();
      step.name = P.name(kv.first, what + " step");
      step.where = P.at(kv.first);
      params = kv.second;
      if (!params.IsNull() && !params.IsMap())
        P.fail(params, what + " step '" + step.name + "' takes a mapping of parameter: value, found " +
                           Parser::kind_of(params));
    } else {
      P.fail(item, what + " entries are a step name or `name: {param: value}` (one step per list entry)");
    }
    if (params && params.IsMap()) step.raw_params = raw_params(P, params);
    out.push_back(std::move(step));
  }
  return out;
}

}  // namespace

std::string StepConfig::canonical() const { return name + "{" + params.canonical() + "}"; }

std::string canonical_steps(const std::vector<StepConfig>& steps) {
  std::string s;
  for (const auto& st : steps) s += (s.empty() ? "" : ";") + st.canonical();
  return s;
}

const PluginInstance* Experiment::mapping(const std::string& id) const { return find_instance(mappings, id); }
const PluginInstance* Experiment::measuring(const std::string& id) const { return find_instance(measurings, id); }
const PluginInstance* Experiment::distance(const std::string& id) const { return find_instance(distances, id); }
const PluginInstance* Experiment::shape(const std::string& id) const { return find_instance(shapes, id); }

const char* to_string(FusionConfig::Normalize normalize) {
  switch (normalize) {
    case FusionConfig::Normalize::rank:
      return "rank";
    case FusionConfig::Normalize::zscore:
      return "zscore";
    case FusionConfig::Normalize::mean:
      return "mean";
  }
  return "?";
}

const char* to_string(FusionConfig::Weights weights) {
  return weights == FusionConfig::Weights::learned ? "learned" : "equal";
}

Experiment parse_experiment(const std::string& path) {
  if (fs::is_directory(fs::path(path)))
    throw ConfigError(path + ": is a folder; give the experiment's YAML file (e.g. configs/demo.yaml)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the experiment file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_experiment_text(ss.str(), path);
}

namespace {

// YAML::Load reads the first document and ignores the rest, so a second one would be dropped
// silently. It is found by its marker, '---' or '...' at column 0 (YAML forbids them inside a
// document, even in block scalars), followed by content. Not YAML::LoadAll: it loops without end
// on some malformed input (fuzz_experiment found one; tests/fuzz/regressions/fuzz_experiment/).
void refuse_second_document(const std::string& text, const std::string& path) {
  bool content = false;
  std::size_t marker_line = 0, line = 0;
  auto is_content = [](std::string_view rest) {
    const auto b = rest.find_first_not_of(" \t\r");
    return b != std::string_view::npos && rest[b] != '#';
  };
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + pos, end - pos);
    ++line;
    const bool marker = (l.compare(0, 3, "---") == 0 || l.compare(0, 3, "...") == 0) &&
                        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content && marker_line == 0) marker_line = line;
    if (is_content(marker ? l.substr(3) : l)) {
      if (marker_line != 0)
        throw ConfigError(path + ":" + std::to_string(marker_line) +
                          ":1: a second YAML document (after '---'); an experiment file holds exactly one");
      content = true;
    }
    pos = end + 1;
  }
}

// yaml-cpp accepts a quoted scalar whose closing quote never comes (it ends it at the end of the
// file), so `dir: "out/q` became a folder named "out/q " and `name: "base` swallowed the rest of
// the file. Every quoted scalar is checked against the text from its opening quote.
void refuse_unterminated_quotes(const YAML::Node& node, const std::string& text, const std::string& path) {
  if (!node.IsDefined()) return;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      refuse_unterminated_quotes(kv.first, text, path);
      refuse_unterminated_quotes(kv.second, text, path);
    }
    return;
  }
  if (node.IsSequence()) {
    for (const auto& child : node) refuse_unterminated_quotes(child, text, path);
    return;
  }
  if (!node.IsScalar() || node.Tag() != "!") return;  // "!": a quoted (non-plain) scalar
  const YAML::Mark mark = node.Mark();
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text.size()) return;
  const char quote = text[static_cast<std::size_t>(mark.pos)];
  if (quote != '"' && quote != '\'') return;
  for (std::size_t i = static_cast<std::size_t>(mark.pos) + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // an escape: the next character is not the closing quote
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is a quote inside a single-quoted scalar
        continue;
      }
      return;
    }
  }
  throw ConfigError(path + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) +
                    ": YAML syntax error: the " + (quote == '"' ? "double" : "single") +
                    " quote opened here is never closed; add the closing " + std::string(1, quote));
}

}  // namespace

namespace {

// The file's one YAML document, with every syntax error located and explained.
YAML::Node load_document(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);  // the first document only
    refuse_second_document(text, path);
  } catch (const YAML::ParserException& e) {
    // yaml-cpp reports a tab as e.g. "illegal map value"; say what is wrong with the line.
    std::string hint;
    std::size_t start = 0;
    for (int line = 0; line < e.mark.line && start != std::string::npos; ++line) {
      start = text.find('\n', start);
      if (start != std::string::npos) ++start;
    }
    if (start != std::string::npos && e.mark.line >= 0) {
      const std::string line = text.substr(start, text.find('\n', start) - start);
      if (line.find('\t') != std::string::npos) hint = " (the line holds a tab: YAML indents with spaces only)";
    }
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg + hint);
  }
  if (root.IsNull()) throw ConfigError(path + ": the experiment file is empty");
  refuse_unterminated_quotes(root, text, path);
  return root;
}

// sfx (the schema version), name and plugin_paths.
void parse_header(const Parser& P, const YAML::Node& root, const std::string& path, const fs::path& base,
                  Experiment& ex) {
  P.check_keys(
      root,
      {"sfx", "name", "plugin_paths", "dataset", "skeleton", "mappings", "measurings", "distances", "shape_descriptors",
       "descriptors", "sweep", "fusion", "evaluation", "output", "limits", "cache", "preprocess", "robustness"},
      "the experiment file");
  if (!root["sfx"]) P.fail(root, "missing 'sfx: 1' (the schema version) at the top of the file");
  P.integer(root["sfx"], "sfx (schema version)", 1, 1);
  ex.name = root["name"] ? P.name(root["name"], "name") : fs::path(path).stem().string();
  // The name is the default output folder results/<name>: one path component, no way out.
  if (root["name"] && (ex.name.find_first_of("/\\") != std::string::npos || ex.name == "." || ex.name == ".."))
    P.fail(root["name"], "name '" + ex.name +
                             "' must be a plain name (no '/', '\\', '.' or '..'): it names the "
                             "default output folder results/<name>; set output.dir to write elsewhere");

  if (const auto pp = root["plugin_paths"]) {
    if (!pp.IsSequence()) P.fail(pp, "plugin_paths must be a list of folders");
    for (const auto& p : pp) ex.plugin_paths.push_back(P.path(p, "plugin_paths entry", base));
  }
}

void parse_dataset(const Parser& P, const YAML::Node& root, const fs::path& base, Experiment& ex) {
  if (!root["dataset"]) P.fail(root, "missing 'dataset:' section");
  {
    const auto d = root["dataset"];
    P.check_keys(d,
                 {"root", "classes", "include_classes", "exclude_classes", "max_per_class", "distractors", "max_faces",
                  "generate"},
                 "dataset");
    ex.dataset.where = P.at(d);
    if (!d["root"]) P.fail(d, "dataset needs 'root: <folder>'");
    ex.dataset.root = P.path(d["root"], "dataset.root", base);
    // A generated dataset writes its own classes.csv, which is then the default.
    if (!d["classes"] && !d["generate"])
      P.fail(d, "dataset needs 'classes: <file>' (CSV file,class or a PSB .cla file)");
    ex.dataset.root_where = P.at(d["root"]);
    if (d["classes"]) {
      ex.dataset.classes = P.path(d["classes"], "dataset.classes", fs::path(ex.dataset.root));
      ex.dataset.classes_where = P.at(d["classes"]);
    } else {
      ex.dataset.classes = (fs::path(ex.dataset.root) / "classes.csv").lexically_normal().string();
      ex.dataset.classes_where = P.at(d);
    }
    if (d["include_classes"]) ex.dataset.include_classes = P.names(d["include_classes"], "dataset.include_classes");
    if (d["exclude_classes"]) ex.dataset.exclude_classes = P.names(d["exclude_classes"], "dataset.exclude_classes");
    if (d["max_per_class"])
      ex.dataset.max_per_class = P.integer(d["max_per_class"], "dataset.max_per_class", 0, 1 << 30);
    if (const auto dd = d["distractors"]) {
      P.check_keys(dd, {"classes", "per_class"}, "dataset.distractors");
      if (!dd["classes"]) P.fail(dd, "dataset.distractors needs 'classes: [...]'");
      ex.dataset.distractor_classes = P.names(dd["classes"], "dataset.distractors.classes");
      if (dd["per_class"])
        ex.dataset.distractors_per_class = P.integer(dd["per_class"], "dataset.distractors.per_class", 0, 1 << 30);
    }
    if (d["max_faces"]) ex.dataset.max_faces = P.integer(d["max_faces"], "dataset.max_faces", 4, 1LL << 40);
    if (const auto g = d["generate"]) {
      P.check_keys(g, {"kind", "per_class", "seed"}, "dataset.generate");
      ex.dataset.generate = g["kind"] ? P.name(g["kind"], "dataset.generate.kind") : "synth";
      if (ex.dataset.generate != "synth") P.fail(g["kind"], "dataset.generate.kind must be 'synth'");
      // Two per class at least: a class of one model has no relevant item, so nothing is scored.
      if (g["per_class"])
        ex.dataset.generate_per_class = P.integer(g["per_class"], "dataset.generate.per_class", 2, 1000);
      if (g["seed"]) ex.dataset.generate_seed = P.integer(g["seed"], "dataset.generate.seed", 0, 1LL << 62);
    }
  }
}

void parse_skeleton(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto s = root["skeleton"];
  if (!s) return;
  P.check_keys(s, {"levels", "refine", "max_refinement_rounds"}, "skeleton");
  if (const auto l = s["levels"]) {
    if (l.IsSequence()) {
      double prev = -INFINITY;
      for (const auto& v : l) {
        double x = P.real(v, "skeleton.levels entry");
        if (!(x > prev)) P.fail(v, "skeleton.levels must be strictly increasing");
        prev = x;
        ex.skeleton.explicit_levels.push_back(x);
      }
      if (ex.skeleton.explicit_levels.empty()) P.fail(l, "skeleton.levels list is empty");
    } else {
      ex.skeleton.levels = P.integer(l, "skeleton.levels", 1, 10000);
    }
  }
  if (s["refine"]) ex.skeleton.refine = P.boolean(s["refine"], "skeleton.refine");
  if (s["max_refinement_rounds"])
    ex.skeleton.max_refinement_rounds = P.integer(s["max_refinement_rounds"], "skeleton.max_refinement_rounds", 0, 30);
}

void parse_descriptors(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto ds = root["descriptors"];
  if (!ds) return;
  if (!ds.IsSequence()) P.fail(ds, "descriptors must be a list of {mapping, measuring, distance}");
  for (const auto& d : ds) {
    P.check_keys(d, {"mapping", "measuring", "distance"}, "a descriptor");
    for (const char* k : {"mapping", "measuring", "distance"})
      if (!d[k]) P.fail(d, std::string("descriptor needs '") + k + ":'");
    auto maps = expand_ids(P, d["mapping"], ex.mappings, "descriptor mapping");
    auto meas = expand_ids(P, d["measuring"], ex.measurings, "descriptor measuring");
    auto dists = expand_ids(P, d["distance"], ex.distances, "descriptor distance");
    for (const auto& a : maps)
      for (const auto& b : meas)
        for (const auto& c : dists) add_descriptor(ex.descriptors, {a, b, c, "", ""});
  }
}

void parse_training(const Parser& P, const YAML::Node& t, TrainingConfig& training) {
  P.check_keys(t, {"models", "per_class", "seed"}, "sweep.training");
  if (t["models"] && t["per_class"]) P.fail(t, "sweep.training takes either 'models' or 'per_class', not both");
  if (t["models"]) {
    training.mode = TrainingConfig::Mode::models;
    training.models = P.names(t["models"], "sweep.training.models");
    // A model listed twice would be two training queries, each finding the other at distance 0.
    if (t["models"].IsSequence())
      for (std::size_t k = 0; k < training.models.size(); ++k)
        for (std::size_t j = 0; j < k; ++j)
          if (training.models[j] == training.models[k])
            P.fail(t["models"][k], "sweep.training.models lists '" + training.models[k] + "' twice (entries " +
                                       std::to_string(j + 1) + " and " + std::to_string(k + 1) +
                                       "); name each model once");
  } else if (t["per_class"]) {
    training.mode = TrainingConfig::Mode::per_class;
    training.per_class = P.integer(t["per_class"], "sweep.training.per_class", 1, 1 << 20);
  } else {
    P.fail(t, "sweep.training needs 'models: [...]' or 'per_class: k'");
  }
  if (t["seed"]) training.seed = P.integer(t["seed"], "sweep.training.seed", 0, 1LL << 62);
}

void parse_sweep(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto s = root["sweep"];
  if (!s) return;
  if (s.IsMap() && s["combine"])
    P.fail(s["combine"],
           "sweep.combine was replaced by the 'fusion:' section; write e.g.\n  fusion:\n    combined: "
           "{members: {top: 3}, weights: learned}\n(see configs/README.md)");
  P.check_keys(s, {"mappings", "measurings", "distance", "shape_descriptors", "training", "criterion", "top_k"},
               "sweep");
  auto& sw = ex.sweep;
  sw.enabled = true;
  sw.where = P.at(s);
  sw.mappings = expand_ids(P, s["mappings"] ? s["mappings"] : YAML::Node("all"), ex.mappings, "sweep.mappings");
  sw.measurings =
      expand_ids(P, s["measurings"] ? s["measurings"] : YAML::Node("all"), ex.measurings, "sweep.measurings");
  // An empty list (or 'all' of an empty section) would leave the sweep nothing to compare.
  if (sw.mappings.empty())
    P.fail(s["mappings"] ? s["mappings"] : s,
           "sweep.mappings selects no mapping instance; name at least one (or 'all' with a 'mappings:' section)");
  if (sw.measurings.empty())
    P.fail(s["measurings"] ? s["measurings"] : s,
           "sweep.measurings selects no measuring instance; name at least one (or 'all' with a 'measurings:' section)");
  if (!s["distance"]) {
    if (ex.distances.size() != 1)
      P.fail(
          s,
          "sweep needs 'distance: <instance>' or a list of them (the ranking is over mapping x measuring x distance)");
    sw.distances = {ex.distances.front().id};
  } else {
    sw.distances = expand_ids(P, s["distance"], ex.distances, "sweep.distance");
    if (sw.distances.empty()) P.fail(s["distance"], "sweep.distance selects no distance instance; name at least one");
    for (std::size_t k = 0; k < sw.distances.size(); ++k)
      for (std::size_t j = 0; j < k; ++j)
        if (sw.distances[j] == sw.distances[k])
          P.fail(s["distance"], "sweep.distance lists '" + sw.distances[k] + "' twice; name each distance once");
  }
  if (const auto sh = s["shape_descriptors"]) sw.shapes = expand_ids(P, sh, ex.shapes, "sweep.shape_descriptors");
  if (const auto t = s["training"]) parse_training(P, t, sw.training);
  if (s["criterion"]) {
    sw.criterion = P.name(s["criterion"], "sweep.criterion");
    const std::vector<std::string> criteria = metric_names();
    if (std::find(criteria.begin(), criteria.end(), sw.criterion) == criteria.end())
      P.fail(s["criterion"], "unknown sweep.criterion '" + sw.criterion + "'" + did_you_mean(sw.criterion, criteria) +
                                 " (valid: " + join_alternatives(criteria, ", ") + ")");
  }
  if (s["top_k"]) sw.top_k = P.integer(s["top_k"], "sweep.top_k", 1, 10000);
  for (const auto& a : sw.mappings)
    for (const auto& b : sw.measurings)
      for (const auto& c : sw.distances) add_descriptor(ex.descriptors, {a, b, c, "", ""});
}

void parse_evaluation(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto e = root["evaluation"];
  if (!e) return;
  P.check_keys(e, {"recall_at", "ties"}, "evaluation");
  if (const auto t = e["ties"]) {
    const std::string rule = P.scalar(t, "evaluation.ties");
    if (rule == "expected")
      ex.evaluation.ties = TieRule::expected;
    else if (rule == "index")
      ex.evaluation.ties = TieRule::index;
    else
      P.fail(t,
             "evaluation.ties must be 'expected' (every order of equally distant models equally likely) or "
             "'index' (the model listed first ranks first), not '" +
                 rule + "'");
  }
  if (const auto r = e["recall_at"]) {
    if (!r.IsSequence()) P.fail(r, "evaluation.recall_at must be a list of ranks");
    for (const auto& v : r) ex.evaluation.recall_at.push_back(P.integer(v, "evaluation.recall_at entry", 1, 1LL << 30));
  }
}

void parse_output(const Parser& P, const YAML::Node& root, const fs::path& base, Experiment& ex) {
  ex.output.dir = (base / "results" / ex.name).lexically_normal().string();
  if (const auto o = root["output"]) {
    P.check_keys(o, {"dir", "report", "matrices", "diagrams", "binary_diagrams"}, "output");
    if (o["dir"]) ex.output.dir = P.path(o["dir"], "output.dir", base);
    if (o["report"]) ex.output.report = P.boolean(o["report"], "output.report");
    if (o["matrices"]) ex.output.matrices = P.boolean(o["matrices"], "output.matrices");
    if (o["diagrams"]) ex.output.diagrams = P.boolean(o["diagrams"], "output.diagrams");
    if (const auto b = o["binary_diagrams"]) {
      static const std::vector<std::string> forms = {"exact", "compact", "none"};
      const std::string form = P.name(b, "output.binary_diagrams");
      if (std::find(forms.begin(), forms.end(), form) == forms.end()) {
        P.fail(b, "unknown output.binary_diagrams '" + form + "'" + did_you_mean(form, forms) +
                      " (valid: exact = lossless binary64, compact = binary32, about 9 bytes per cornerpoint, none)");
      }
      ex.output.binary_diagrams = form == "none" ? "" : form;
    }
  }
}

void parse_limits(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto l = root["limits"];
  if (!l) return;
  P.check_keys(l, {"max_models", "max_descriptors", "max_matrix_entries"}, "limits");
  if (l["max_models"]) ex.limits.max_models = P.integer(l["max_models"], "limits.max_models", 1, 1LL << 40);
  if (l["max_descriptors"])
    ex.limits.max_descriptors = P.integer(l["max_descriptors"], "limits.max_descriptors", 1, 1LL << 30);
  if (l["max_matrix_entries"])
    ex.limits.max_matrix_entries = P.integer(l["max_matrix_entries"], "limits.max_matrix_entries", 1, 1LL << 50);
}

void parse_cache(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto c = root["cache"];
  if (!c) return;
  P.check_keys(c, {"skeletal_graphs", "fields"}, "cache");
  if (c["skeletal_graphs"]) ex.cache.skeletal_graphs = P.boolean(c["skeletal_graphs"], "cache.skeletal_graphs");
  if (c["fields"]) ex.cache.fields = P.boolean(c["fields"], "cache.fields");
}

// A shape descriptor's id is a descriptor id of its own, and a fused descriptor's name too: they
// must not collide with each other (size-function ids hold '/', so they cannot).
void check_instance_names(const Parser& P, const YAML::Node& root, const Experiment& ex) {
  for (const auto& sh : ex.shapes)
    if (sh.id.find('/') != std::string::npos)
      P.fail(root["shape_descriptors"], "shape descriptor name '" + sh.id + "' must not hold '/'");
}

// `members:` of a fusion: all, size-functions, {top: K} or a list of descriptor ids ('*' = any text).
void parse_fusion_members(const Parser& P, const YAML::Node& m, FusionConfig& f) {
  if (m.IsScalar() && m.Scalar() == "all") {
    f.members = FusionConfig::Members::all;
  } else if (m.IsScalar() && m.Scalar() == "size-functions") {
    f.members = FusionConfig::Members::size_functions;
  } else if (m.IsMap()) {
    P.check_keys(m, {"top"}, "fusion." + f.name + ".members");
    if (!m["top"]) P.fail(m, "fusion." + f.name + ".members: write {top: K} for the sweep's first K descriptors");
    f.members = FusionConfig::Members::top;
    f.top = P.integer(m["top"], "fusion." + f.name + ".members.top", 2, 100000);
  } else {
    f.members = FusionConfig::Members::list;
    f.member_ids = P.names(m, "fusion." + f.name + ".members");
  }
}

FusionConfig parse_fusion(const Parser& P, const YAML::Node& key, const YAML::Node& value) {
  FusionConfig f;
  f.name = P.name(key, "fusion name");
  f.where = P.at(key);
  if (f.name.find('/') != std::string::npos || f.name == "all")
    P.fail(key, "fusion name '" + f.name + "' must be a plain name (no '/', not 'all')");
  const std::string ctx = "fusion." + f.name;
  if (value.IsNull()) return f;
  P.check_keys(value, {"members", "normalize", "weights"}, ctx);
  if (value["members"]) parse_fusion_members(P, value["members"], f);
  if (const auto n = value["normalize"]) {
    const std::string v = P.name(n, ctx + ".normalize");
    if (v == "rank")
      f.normalize = FusionConfig::Normalize::rank;
    else if (v == "zscore")
      f.normalize = FusionConfig::Normalize::zscore;
    else if (v == "mean")
      f.normalize = FusionConfig::Normalize::mean;
    else
      P.fail(n, ctx + ".normalize must be rank (per-query ranks, symmetrised; the default), zscore or mean, not '" + v +
                    "'" + did_you_mean(v, {"rank", "zscore", "mean"}));
  }
  if (const auto w = value["weights"]) {
    const std::string v = P.name(w, ctx + ".weights");
    if (v == "equal")
      f.weights = FusionConfig::Weights::equal;
    else if (v == "learned")
      f.weights = FusionConfig::Weights::learned;
    else
      P.fail(w, ctx + ".weights must be equal or learned (on the sweep's training set), not '" + v + "'" +
                    did_you_mean(v, {"equal", "learned"}));
  }
  return f;
}

void parse_fusions(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto fs_node = root["fusion"];
  if (!fs_node) return;
  if (!fs_node.IsMap()) P.fail(fs_node, "fusion must map names to {members, normalize, weights}");
  std::set<std::string> taken;
  for (const auto& sh : ex.shapes) taken.insert(sh.id);
  for (const auto& kv : fs_node) {
    FusionConfig f = parse_fusion(P, kv.first, kv.second);
    if (!taken.insert(f.name).second)
      P.fail(kv.first, "fusion name '" + f.name + "' is already used (by another fusion or a shape descriptor)");
    if (f.members == FusionConfig::Members::top && !ex.sweep.enabled)
      P.fail(kv.second["members"], "fusion." + f.name + ".members {top: K} needs a 'sweep:' section to rank by");
    if (f.weights == FusionConfig::Weights::learned &&
        !(ex.sweep.enabled && ex.sweep.training.mode != TrainingConfig::Mode::none))
      P.fail(kv.second["weights"], "fusion." + f.name +
                                       ".weights: learned needs the sweep's training set "
                                       "(sweep.training); use equal, or add one");
    if (f.members == FusionConfig::Members::list)
      for (const auto& id : f.member_ids) {
        bool found = false;
        for (const auto& d : ex.descriptors) found |= glob_match(id, d.id());
        if (!found) {
          std::vector<std::string> avail;
          for (const auto& d : ex.descriptors) avail.push_back(d.id());
          P.fail(kv.second["members"], "fusion." + f.name + ".members: no descriptor matches '" + id + "'" +
                                           did_you_mean(id, avail) +
                                           " (write mapping/measuring/distance ids, shape "
                                           "descriptor names, '*' for any text)");
        }
      }
    ex.fusions.push_back(std::move(f));
  }
}

VariantConfig parse_variant(const Parser& P, const YAML::Node& key, const YAML::Node& value) {
  VariantConfig v;
  v.name = P.name(key, "robustness variant name");
  v.where = P.at(key);
  const std::string ctx = "robustness.variants." + v.name;
  P.check_keys(value, {"degrade", "preprocess"}, ctx);
  if (!value["degrade"]) P.fail(value, ctx + " needs 'degrade: [...]' (how the copy is damaged)");
  v.degrade = parse_steps(P, value["degrade"], ctx + ".degrade");
  if (v.degrade.empty()) P.fail(value["degrade"], ctx + ".degrade is empty");
  if (value["preprocess"]) v.preprocess = parse_steps(P, value["preprocess"], ctx + ".preprocess");
  return v;
}

// robustness.descriptors: descriptor ids of the experiment, or all (empty).
std::vector<std::string> parse_robustness_descriptors(const Parser& P, const YAML::Node& d, const Experiment& ex) {
  std::vector<std::string> names = P.names(d, "robustness.descriptors");
  if (!(names.size() == 1 && names[0] == "all")) {
    for (const auto& id : names) {
      bool found = false;
      for (const auto& de : ex.descriptors) found |= de.id() == id;
      if (!found) {
        std::vector<std::string> avail;
        for (const auto& de : ex.descriptors) avail.push_back(de.id());
        P.fail(d, "robustness.descriptors: no descriptor '" + id + "' (write mapping/measuring/distance ids)" +
                      did_you_mean(id, avail));
      }
    }
  } else {
    names.clear();
  }
  return names;
}

void parse_robustness(const Parser& P, const YAML::Node& root, Experiment& ex) {
  const auto rb = root["robustness"];
  if (!rb) return;
  P.check_keys(rb, {"variants", "per_class", "seed", "descriptors"}, "robustness");
  auto& rc = ex.robustness;
  rc.where = P.at(rb);
  if (!rb["variants"]) P.fail(rb, "robustness needs 'variants:' (name: {degrade: [...], preprocess: [...]})");
  const auto vs = rb["variants"];
  if (!vs.IsMap()) P.fail(vs, "robustness.variants must map variant names to {degrade: [...], preprocess: [...]}");
  std::set<std::string> seen;
  for (const auto& kv : vs) {
    VariantConfig v = parse_variant(P, kv.first, kv.second);
    if (!seen.insert(v.name).second) P.fail(kv.first, "duplicate robustness variant '" + v.name + "'");
    rc.variants.push_back(std::move(v));
  }
  if (rc.variants.empty()) P.fail(vs, "robustness.variants is empty");
  if (rb["per_class"]) rc.per_class = P.integer(rb["per_class"], "robustness.per_class", 0, 1 << 20);
  if (rb["seed"]) rc.seed = P.integer(rb["seed"], "robustness.seed", 0, 1LL << 62);
  if (const auto d = rb["descriptors"]) rc.descriptors = parse_robustness_descriptors(P, d, ex);
}

}  // namespace

Experiment parse_experiment_text(const std::string& text, const std::string& path) {
  Parser P(path);
  const YAML::Node root = load_document(text, path);
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  Experiment ex;
  ex.path = path;
  ex.source_text = text;
  parse_header(P, root, path, base, ex);
  parse_dataset(P, root, base, ex);
  parse_skeleton(P, root, ex);
  if (root["mappings"]) parse_instances(P, root["mappings"], PluginKind::mapping, "mappings", ex.mappings);
  if (root["measurings"]) parse_instances(P, root["measurings"], PluginKind::measuring, "measurings", ex.measurings);
  if (root["distances"]) parse_instances(P, root["distances"], PluginKind::distance, "distances", ex.distances);
  if (root["shape_descriptors"])
    parse_instances(P, root["shape_descriptors"], PluginKind::descriptor, "shape_descriptors", ex.shapes);
  check_instance_names(P, root, ex);
  parse_descriptors(P, root, ex);
  // Every shape descriptor is a descriptor of its own (its distance is its own).
  for (const auto& sh : ex.shapes) add_descriptor(ex.descriptors, {"", "", "", sh.id, ""});
  parse_sweep(P, root, ex);
  parse_fusions(P, root, ex);
  parse_evaluation(P, root, ex);
  parse_output(P, root, base, ex);
  parse_limits(P, root, ex);
  parse_cache(P, root, ex);
  if (const auto pp = root["preprocess"]) ex.preprocess = parse_steps(P, pp, "preprocess");
  parse_robustness(P, root, ex);
  if (ex.descriptors.empty()) P.fail(root, "nothing to compute: add a 'descriptors:' list or a 'sweep:' section");
  if (ex.descriptors.size() > ex.limits.max_descriptors)
    P.fail(root, "the experiment builds " + std::to_string(ex.descriptors.size()) +
                     " descriptors, more than limits.max_descriptors = " + std::to_string(ex.limits.max_descriptors) +
                     "; narrow the sweep or raise the limit");
  return ex;
}

}  // namespace sfx
