#include "core/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace mcvo {
namespace {

int mark_line(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) {
    // A null node still carries a mark when it came from the file.
  }
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

// "a.b.c" -> {a, b, c}; an empty component is an InputError from `source`.
std::vector<std::string> split_key_path(const std::string& key, const std::string& source) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw InputError(source, 0, key, "empty component in key path");
    parts.push_back(p);
  }
  return parts;
}

// root[a][b][c] = value, creating maps on the way; a non-map on the way is an InputError.
void set_key_path(YAML::Node root, const std::vector<std::string>& parts, const YAML::Node& value,
                  const std::string& key, const std::string& source) {
  // Walk down by value (yaml-cpp nodes are handles: assign through them).
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
      throw InputError(source, 0, key, "'" + parts[i] + "' is not a map");
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    if (!next.IsMap()) throw InputError(source, 0, key, "'" + parts[i] + "' is not a map");
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

// A key without a line in the file may have come from --set: say so, once.
std::string or_set(const std::string& file) {
  return file.find("--set") == std::string::npos ? file + " (or --set)" : file;
}

// 1-based number of the first line up to `last_line` whose indentation holds a tab, 0 if none.
// yaml-cpp reports such a tab as e.g. "illegal map value"; the user needs to hear "tab".
int first_tab_indented_line(const std::string& text, int last_line) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; n <= last_line && std::getline(in, line); ++n) {
    const size_t indent_end = line.find_first_not_of(" \t");
    if (indent_end == std::string::npos) continue;  // blank lines do not indent anything
    if (line.find('\t') < indent_end) return n;
  }
  return 0;
}

// Aliases make the document a graph: a cycle (`a: &x [*x]`) sends every walk over it (this one,
// the emitter) into endless recursion, and aliases of aliases multiply the nodes a walk visits
// (a "billion laughs" file). Both are refused while walking for repeated keys (found by fuzzing).
struct NodeWalk {
  std::vector<int> open;  // source positions of the maps and lists being walked (ancestors)
  size_t visited = 0;     // maps and lists visited, aliases expanded
};
constexpr size_t kMaxYamlCollections = 100000;

// yaml-cpp keeps every entry of a repeated key and lookups return the first: a later value
// would be silently ignored, so a repeated key anywhere in the document is refused.
void check_unique_keys(const YAML::Node& n, const std::string& file, const std::string& path, NodeWalk& walk) {
  if (!n.IsMap() && !n.IsSequence()) return;
  const int pos = n.Mark().pos;
  if (std::find(walk.open.begin(), walk.open.end(), pos) != walk.open.end())
    throw InputError(file, mark_line(n), path, "no alias that refers to a map or list containing it (a cycle)");
  if (++walk.visited > kMaxYamlCollections)
    throw InputError(file, mark_line(n), path,
                     "at most " + std::to_string(kMaxYamlCollections) + " maps and lists, aliases expanded");
  walk.open.push_back(pos);
  if (n.IsMap()) {
    std::map<std::string, int> first_line;
    for (auto it = n.begin(); it != n.end(); ++it) {
      // A map or list as a key (`? [a] : 1`) has no text: every lookup by name would throw.
      if (it->first.IsMap() || it->first.IsSequence())
        throw InputError(file, mark_line(it->first), path, "keys that are plain names, not maps or lists");
      if (!it->first.IsScalar()) continue;
      const std::string key = it->first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      const int line = mark_line(it->first);
      const auto [pos, inserted] = first_line.emplace(key, line);
      if (!inserted)
        throw InputError(file, line, full,
                         "duplicate key (first given on line " + std::to_string(pos->second) +
                             "); give each key once");
      check_unique_keys(it->second, file, full, walk);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) check_unique_keys(n[i], file, path + "[" + std::to_string(i) + "]", walk);
  }
  walk.open.pop_back();
}

std::string range_text(double lo, double hi) {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "";
  if (has_lo && has_hi) return "[" + format_number(lo) + ", " + format_number(hi) + "]";
  if (has_lo) return ">= " + format_number(lo);
  return "<= " + format_number(hi);
}

}  // namespace

YAML::Node key_docs_to_yaml(const std::vector<KeyDoc>& docs) {
  YAML::Node root(YAML::NodeType::Map);
  for (const KeyDoc& d : docs)
    // Strings stay strings ("yes" is not a bool here); the rest is YAML text of its type.
    set_key_path(root, split_key_path(d.key, "key docs"),
                 d.type == "string" ? YAML::Node(d.default_value) : YAML::Load(d.default_value), d.key, "key docs");
  return root;
}

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

YAML::Node load_yaml_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "file not found");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory; expected a YAML file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, "", "cannot open the file for reading");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw InputError(path, 0, "", "cannot read the file");
  return parse_yaml_string(text, path);
}

YAML::Node parse_yaml_string(const std::string& text, const std::string& name) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    const int line = e.mark.line + 1;
    if (const int tab = first_tab_indented_line(text, line); tab > 0)
      throw InputError(name, tab, "", "a tab is not allowed for indentation in YAML; indent with spaces");
    throw InputError(name, line, "", "YAML syntax error: " + e.msg);
  }
  if (n.IsNull() || !n.IsDefined()) return YAML::Node(YAML::NodeType::Map);
  if (!n.IsMap()) throw InputError(name, mark_line(n), "", "expected a YAML map at the top level");
  NodeWalk walk;
  check_unique_keys(n, name, "", walk);
  return n;
}

void apply_overrides(YAML::Node& root, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set", 0, a, "expected key.path=value");
    const std::string key = a.substr(0, eq), text = a.substr(eq + 1);
    const std::vector<std::string> parts = split_key_path(key, "--set");
    YAML::Node value;
    try {
      value = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw InputError("--set", 0, key, "value is not valid YAML: " + e.msg);
    }
    NodeWalk walk;  // the same refusals as for a file: repeated keys, alias cycles
    check_unique_keys(value, "--set", key, walk);
    set_key_path(root, parts, value, key, "--set");
  }
}

ConfigReader::ConfigReader(YAML::Node node, std::string file, std::string prefix, std::vector<KeyDoc>* docs)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)), docs_(docs) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw InputError(file_, mark_line(node_), prefix_, "expected a map of keys");
}

ConfigReader ConfigReader::checking(std::string prefix) {
  ConfigReader r(YAML::Node(), "", std::move(prefix));
  r.checking_ = true;
  return r;
}

void ConfigReader::fail_check(const std::string& key, const std::string& value, const std::string& expected) const {
  throw InputError("", 0, path(key), path(key) + " = " + value + ": expected " + expected);
}

int ConfigReader::line_of(const std::string& key) const {
  if (!node_.IsDefined() || !node_.IsMap()) return 0;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.as<std::string>() == key) return mark_line(it->first);
  }
  return 0;
}

void ConfigReader::fail(const std::string& key, const std::string& expected) const {
  const int line = line_of(key);
  throw InputError(line > 0 ? file_ : or_set(file_), line, path(key), expected);
}

bool ConfigReader::has(const std::string& key) const {
  return node_.IsDefined() && node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node ConfigReader::value_node(const std::string& key) {
  used_.push_back(key);
  if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node();
  return node_[key];
}

void ConfigReader::record(const std::string& key, const std::string& type, const std::string& def,
                          const std::string& range, const std::string& meaning) {
  if (!docs_) return;
  const std::string full = path(key);
  for (const KeyDoc& d : *docs_)
    if (d.key == full) return;
  docs_->push_back(KeyDoc{full, type, def, range, meaning});
}

void ConfigReader::read(const std::string& key, double& value, const std::string& meaning, double lo,
                        double hi) {
  record(key, "float", format_number(value), range_text(lo, hi), meaning);
  if (checking_) {
    if (!std::isfinite(value)) fail_check(key, format_number(value), "a finite number");
    if (value < lo || value > hi) fail_check(key, format_number(value), range_text(lo, hi));
    return;
  }
  YAML::Node n = value_node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(key, "expected a number");
  if (!std::isfinite(v)) fail(key, "expected a finite number, got " + n.Scalar());
  if (v < lo || v > hi) fail(key, "value " + n.Scalar() + " is outside " + range_text(lo, hi));
  value = v;
}

void ConfigReader::read(const std::string& key, int& value, const std::string& meaning, int lo, int hi) {
  int64_t v = value;
  read(key, v, meaning, lo, hi);
  value = static_cast<int>(v);
  if (docs_ && !docs_->empty() && docs_->back().key == path(key)) docs_->back().type = "int";
}

void ConfigReader::read(const std::string& key, int64_t& value, const std::string& meaning, int64_t lo,
                        int64_t hi) {
  const bool lo_free = lo == std::numeric_limits<int64_t>::min() || lo == std::numeric_limits<int>::min();
  const bool hi_free = hi == std::numeric_limits<int64_t>::max() || hi == std::numeric_limits<int>::max();
  record(key, "int", std::to_string(value),
         range_text(lo_free ? -kInf : static_cast<double>(lo), hi_free ? kInf : static_cast<double>(hi)),
         meaning);
  if (checking_) {
    if (value < lo || value > hi)
      fail_check(key, std::to_string(value),
                 range_text(lo_free ? -kInf : static_cast<double>(lo), hi_free ? kInf : static_cast<double>(hi)));
    return;
  }
  YAML::Node n = value_node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) fail(key, "expected an integer");
  if (v < lo || v > hi) {
    fail(key, "value " + n.Scalar() + " is outside " +
                  range_text(lo_free ? -kInf : static_cast<double>(lo), hi_free ? kInf : static_cast<double>(hi)));
  }
  value = v;
}

void ConfigReader::read(const std::string& key, bool& value, const std::string& meaning) {
  record(key, "bool", value ? "true" : "false", "true|false", meaning);
  if (checking_) return;
  YAML::Node n = value_node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "expected true or false");
  value = v;
}

void ConfigReader::read(const std::string& key, std::string& value, const std::string& meaning,
                        const std::vector<std::string>& choices) {
  record(key, "string", value, choices.empty() ? "" : "one of " + join(choices, "|"), meaning);
  if (checking_) {
    if (!choices.empty() && std::find(choices.begin(), choices.end(), value) == choices.end())
      fail_check(key, value, "one of " + join(choices, "|"));
    return;
  }
  YAML::Node n = value_node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsScalar()) fail(key, "expected a string");
  const std::string v = n.Scalar();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
    fail(key, "'" + v + "' is not one of " + join(choices, "|"));
  value = v;
}

void ConfigReader::read(const std::string& key, std::vector<double>& value, const std::string& meaning,
                        size_t min_size, size_t max_size, double lo, double hi) {
  std::string def = "[";
  for (size_t i = 0; i < value.size(); ++i) def += (i ? ", " : "") + format_number(value[i]);
  def += "]";
  std::string range = range_text(lo, hi);
  if (min_size == max_size) range = std::to_string(min_size) + " values" + (range.empty() ? "" : " in " + range);
  record(key, "list of float", def, range, meaning);
  if (checking_) {
    for (double v : value)
      if (!std::isfinite(v) || v < lo || v > hi) fail_check(key, def, "entries in " + range_text(lo, hi));
    if (value.size() < min_size || value.size() > max_size)
      fail_check(key, def,
                 min_size == max_size ? std::to_string(min_size) + " numbers"
                                      : "between " + std::to_string(min_size) + " and " + std::to_string(max_size) +
                                            " numbers");
    return;
  }
  YAML::Node n = value_node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsSequence()) fail(key, "expected a list of numbers like [1, 2, 3]");
  std::vector<double> out;
  for (const auto& e : n) {
    double v = 0;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !std::isfinite(v))
      fail(key, "expected a list of finite numbers");
    if (v < lo || v > hi) fail(key, "entry " + e.Scalar() + " is outside " + range_text(lo, hi));
    out.push_back(v);
  }
  if (out.size() < min_size || out.size() > max_size) {
    fail(key, "expected " + (min_size == max_size ? std::to_string(min_size)
                                                  : "between " + std::to_string(min_size) + " and " +
                                                        std::to_string(max_size)) +
                  " numbers, got " + std::to_string(out.size()));
  }
  value = out;
}

ConfigReader ConfigReader::child(const std::string& key, const std::string& meaning) {
  (void)meaning;
  if (checking_) {
    ConfigReader c = checking(path(key));
    c.docs_ = docs_;
    return c;
  }
  YAML::Node n = value_node(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "expected a map of keys");
  return ConfigReader(n.IsDefined() ? n : YAML::Node(), file_, path(key), docs_);
}

YAML::Node ConfigReader::raw(const std::string& key) { return value_node(key); }

void ConfigReader::finish() const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (std::find(used_.begin(), used_.end(), k) == used_.end()) {
      std::vector<std::string> known = used_;
      std::sort(known.begin(), known.end());
      known.erase(std::unique(known.begin(), known.end()), known.end());
      const int line = mark_line(it->first);
      throw InputError(line > 0 ? file_ : or_set(file_), line, path(k),
                       "unknown key; expected one of: " + join(known, ", "));
    }
  }
}

std::string markdown_key_table(const std::vector<KeyDoc>& docs) {
  std::string out = "| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
  auto esc = [](std::string s) {
    std::string r;
    for (char c : s) r += (c == '|') ? std::string("\\|") : std::string(1, c);
    return r;
  };
  for (const KeyDoc& d : docs) {
    out += "| `" + d.key + "` | " + d.type + " | `" + esc(d.default_value) + "` | " + esc(d.range) + " | " +
           esc(d.meaning) + " |\n";
  }
  return out;
}

}  // namespace mcvo
