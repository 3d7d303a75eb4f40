#include <sfx/experiment/dataset.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <boost/filesystem.hpp>

#include <sfx/error.hpp>

namespace sfx {

namespace fs = boost::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

struct Entry {
  std::string name, path, klass;
  int line = 0;  // in the class file (CSV), 0 if not known
};

// The fields of one CSV line (RFC 4180 quoting: "a,b" is one field, "" inside quotes is a quote),
// each trimmed outside its quotes.
std::vector<std::string> csv_fields(const std::string& line, const std::string& where) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) throw ConfigError(where + ": a quoted field is not closed (a '\"' is missing)");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        throw ConfigError(where + ": unexpected text after a quoted field: '" + line.substr(i) + "'");
    } else {
      const std::size_t comma = line.find(',', i);
      field = trim(line.substr(i, comma == std::string::npos ? std::string::npos : comma - i));
      i = comma == std::string::npos ? line.size() : comma;
    }
    fields.push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

std::vector<Entry> read_csv(const std::string& file, const std::string& root) {
  std::ifstream in(file);
  std::vector<Entry> out;
  std::string line;
  int lineno = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++lineno;
    // Spreadsheets save UTF-8 with a byte-order mark.
    if (lineno == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = csv_fields(t, file + ":" + std::to_string(lineno));
    if (fields.size() < 2)
      throw ConfigError(file + ":" + std::to_string(lineno) + ": expected 'file,class', found '" + t + "'");
    std::string name = fields[0], klass = fields[1];
    if (!header_seen) {
      header_seen = true;
      if (name == "file" && klass == "class") continue;
    }
    if (fields.size() > 2)
      throw ConfigError(file + ":" + std::to_string(lineno) + ": expected two columns 'file,class', found '" + t + "'");
    if (name.empty()) throw ConfigError(file + ":" + std::to_string(lineno) + ": empty file name");
    fs::path p(name);
    if (p.is_relative()) p = fs::path(root) / p;
    out.push_back({name, p.lexically_normal().string(), klass, lineno});
  }
  return out;
}

// PSB .cla: "PSB 1", "numClasses numModels", then per class "name parent count" and count ids.
std::vector<Entry> read_cla(const std::string& file, const std::string& root) {
  std::ifstream in(file);
  std::vector<std::string> tokens;
  std::vector<int> token_line;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tok;
    while (ls >> tok) {
      tokens.push_back(tok);
      token_line.push_back(lineno);
    }
  }
  std::size_t i = 0;
  auto next = [&](const char* what) -> std::string {
    if (i >= tokens.size())
      throw ConfigError(file + ": truncated .cla file: expected " + what + " after line " + std::to_string(lineno));
    return tokens[i++];
  };
  auto number = [&](const char* what) -> long {
    const std::string t = next(what);
    char* end = nullptr;
    long v = std::strtol(t.c_str(), &end, 10);
    if (*end || v < 0)
      throw ConfigError(file + ":" + std::to_string(token_line[i - 1]) + ": expected " + what + ", found '" + t + "'");
    return v;
  };
  if (next("'PSB'") != "PSB") throw ConfigError(file + ":1: not a PSB .cla file (it must start with 'PSB 1')");
  number("the format version");
  const long classes = number("the number of classes");
  number("the number of models");
  // Index files under root by stem, so that id 123 finds m123.off, 123.off.gz, ...
  std::map<std::string, std::string> by_stem;
  boost::system::error_code ec;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    if (!fs::is_regular_file(it->path())) continue;
    std::string stem = it->path().filename().string();
    stem = stem.substr(0, stem.find('.'));
    by_stem.emplace(stem, it->path().string());
  }
  std::vector<Entry> out;
  for (long c = 0; c < classes; ++c) {
    const std::string name = next("a class name");
    next("a parent class name");
    const long count = number("the class's model count");
    for (long k = 0; k < count; ++k) {
      const std::string id = next("a model id");
      std::string path;
      for (const auto& stem : {"m" + id, id})
        if (auto it = by_stem.find(stem); it != by_stem.end()) {
          path = it->second;
          break;
        }
      if (path.empty()) path = (fs::path(root) / ("m" + id + ".off")).string();  // reported missing later
      out.push_back({id, path, name});
    }
  }
  return out;
}

// Where a dataset key was written, for messages: the key's own line, else the dataset block's.
std::string at(const DatasetConfig& config, const SourceLocation& specific) {
  const SourceLocation& w = specific.line ? specific : config.where;
  return w.line ? " at " + w.str() : std::string();
}

// Configuration mistakes (exit status 2), checked root first: a wrong root also moves the class file.
void check_dataset_paths(const DatasetConfig& config) {
  if (!fs::is_directory(config.root))
    throw ConfigError(config.root + ": dataset folder " + (fs::exists(config.root) ? "is a file" : "not found") +
                      " (dataset.root" + at(config, config.root_where) + "); give the folder that holds the meshes");
  if (!fs::is_regular_file(config.classes))
    throw ConfigError(config.classes + ": class file " +
                      (fs::is_directory(config.classes) ? "is a folder" : "not found") + " (dataset.classes" +
                      at(config, config.classes_where) + ")");
}

bool listed(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The first 20 named classes, for a message about a class filter that names none of them.
std::string some_classes(const std::map<std::string, int>& known) {
  std::string classes;
  std::size_t shown = 0;
  for (const auto& k : known) {
    if (k.first.empty()) continue;
    if (++shown > 20) {
      classes += ", ...";
      break;
    }
    classes += (classes.empty() ? "" : ", ") + k.first;
  }
  return classes;
}

// Every class a filter names must exist, and no class may be both filtered and a distractor.
void check_class_filters(const DatasetConfig& config, const std::vector<Entry>& entries) {
  std::map<std::string, int> known;
  for (const auto& e : entries) known.emplace(e.klass, 0);
  for (const auto* filter : {&config.include_classes, &config.exclude_classes, &config.distractor_classes})
    for (const auto& c : *filter)
      if (!known.count(c))
        throw ConfigError(config.classes + ": class filter names '" + c + "', which no model of the class file has (" +
                          "its classes: " + some_classes(known) + ")");

  // A class both kept (or dropped) and turned into distractors is a contradiction: distractors won
  // silently, and the class's queries were gone.
  for (const auto& c : config.distractor_classes)
    for (const auto* filter : {&config.include_classes, &config.exclude_classes})
      if (listed(*filter, c))
        throw ConfigError(config.classes + ": class '" + c +
                          "' is in dataset.distractors.classes and also in dataset." +
                          (filter == &config.include_classes ? "include_classes" : "exclude_classes") +
                          "; a class is either queried, left out, or used as distractors: name it in one list");
}

// One mesh must not enter twice under two spellings (cup/1.off, ./cup/1.off, a link to it): it
// would find itself at distance 0 and inflate its class's scores.
void check_no_duplicates(const DatasetConfig& config, const std::vector<Entry>& entries) {
  std::map<std::string, const Entry*> seen_names, seen_files;
  auto line_of = [&](const Entry& e) {
    return e.line ? config.classes + ":" + std::to_string(e.line) : config.classes;
  };
  auto describe = [](const Entry& e) {
    return "'" + e.name + "' (" + (e.klass.empty() ? "no class" : "class '" + e.klass + "'") + ")";
  };
  for (const auto& e : entries) {
    if (auto [it, fresh] = seen_names.emplace(e.name, &e); !fresh)
      throw ConfigError(line_of(e) + ": model " + describe(e) + " is listed twice; first at " + line_of(*it->second) +
                        " as " + describe(*it->second) + "; keep one line per model");
    boost::system::error_code canonical_ec;
    fs::path file = fs::weakly_canonical(e.path, canonical_ec);
    if (canonical_ec) file = e.path;
    if (auto [it, fresh] = seen_files.emplace(file.string(), &e); !fresh)
      throw ConfigError(line_of(e) + ": model " + describe(e) + " is the same file as " + describe(*it->second) +
                        " at " + line_of(*it->second) + " (" + file.string() + "); keep one line per mesh");
  }
}

// Whether an entry passes the class filters and per-class caps (counted in `per_class`), and if
// so whether it is a distractor (no class, or a class turned into distractors).
bool select_entry(const DatasetConfig& config, const Entry& e, std::map<std::string, std::size_t>& per_class,
                  bool& distractor) {
  distractor = e.klass.empty();
  if (distractor) return true;
  if (listed(config.distractor_classes, e.klass)) {
    if (config.distractors_per_class && per_class["\x01" + e.klass] >= config.distractors_per_class) return false;
    ++per_class["\x01" + e.klass];
    distractor = true;
    return true;
  }
  if (!config.include_classes.empty() && !listed(config.include_classes, e.klass)) return false;
  if (listed(config.exclude_classes, e.klass)) return false;
  if (config.max_per_class && per_class[e.klass] >= config.max_per_class) return false;
  ++per_class[e.klass];
  return true;
}

// The selected models in class-file order; labels number the classes in order of first use.
Dataset select_models(const DatasetConfig& config, const std::vector<Entry>& entries) {
  Dataset ds;
  ds.root = config.root;
  std::map<std::string, std::size_t> per_class;
  for (const auto& e : entries) {
    bool distractor = false;
    if (!select_entry(config, e, per_class, distractor)) continue;
    Model m{e.name, e.path, -1, distractor ? e.klass : std::string()};
    if (!distractor) {
      auto it = std::find(ds.class_names.begin(), ds.class_names.end(), e.klass);
      if (it == ds.class_names.end()) {
        ds.class_names.push_back(e.klass);
        it = ds.class_names.end() - 1;
      }
      m.label = static_cast<int>(it - ds.class_names.begin());
    }
    ds.models.push_back(std::move(m));
  }
  return ds;
}

}  // namespace

Dataset load_dataset(const DatasetConfig& config) {
  check_dataset_paths(config);
  const bool cla = fs::path(config.classes).extension() == ".cla";
  std::vector<Entry> entries = cla ? read_cla(config.classes, config.root) : read_csv(config.classes, config.root);
  if (entries.empty()) throw ConfigError(config.classes + ": lists no models");
  check_class_filters(config, entries);
  check_no_duplicates(config, entries);
  Dataset ds = select_models(config, entries);
  if (ds.models.empty()) throw ConfigError(config.classes + ": no model is left after the class filters");
  return ds;
}

}  // namespace sfx
