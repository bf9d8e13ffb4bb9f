#pragma once
// Reading YAML into option structs at the edge (CLI, scenario loader).
// Every read names its key, meaning and range, so the same calls validate input,
// report file/line/key on error, and generate the key reference in docs/.
#include <limits>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.hpp"

namespace mcvo {

struct KeyDoc {
  std::string key;            // full dotted path, e.g. "rig.baseline_m"
  std::string type;           // "float", "int", "bool", "string", "list of float", ...
  std::string default_value;  // as YAML text
  std::string range;          // "[0, 10]", "one of a|b", "" if free
  std::string meaning;
};

// Loads a YAML file; a missing file or a syntax error throws InputError with file and line.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node parse_yaml_string(const std::string& text, const std::string& name);

// Applies command-line overrides "a.b.c=value" (value parsed as YAML) to a map.
// A malformed assignment throws InputError naming "--set".
void apply_overrides(YAML::Node& root, const std::vector<std::string>& assignments);

class ConfigReader {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // node may be null/undefined (everything keeps its default). prefix is the dotted path of
  // node inside the file ("" for the root). docs, if given, records every key read.
  ConfigReader(YAML::Node node, std::string file, std::string prefix = "",
               std::vector<KeyDoc>* docs = nullptr);

  // A reader that reads nothing and instead checks the value each read() is given against the
  // range, choices or list size declared in that call: the option structs' check() runs their
  // own reader through one of these, so each range is declared once (in the read() call) and
  // serves the file, the check and the docs. A violation throws InputError whose key() is the
  // dotted path and whose expected() reads "path = value: expected <range>".
  static ConfigReader checking(std::string prefix = "");

  void read(const std::string& key, double& value, const std::string& meaning,
            double lo = -kInf, double hi = kInf);
  void read(const std::string& key, int& value, const std::string& meaning,
            int lo = std::numeric_limits<int>::min(), int hi = std::numeric_limits<int>::max());
  void read(const std::string& key, int64_t& value, const std::string& meaning,
            int64_t lo = std::numeric_limits<int64_t>::min(),
            int64_t hi = std::numeric_limits<int64_t>::max());
  void read(const std::string& key, bool& value, const std::string& meaning);
  void read(const std::string& key, std::string& value, const std::string& meaning,
            const std::vector<std::string>& choices = {});
  void read(const std::string& key, std::vector<double>& value, const std::string& meaning,
            size_t min_size = 0, size_t max_size = std::numeric_limits<size_t>::max(),
            double lo = -kInf, double hi = kInf);

  // Records a key that is read by hand (lists of maps, lists of strings) in the key docs.
  void document(const std::string& key, const std::string& type, const std::string& default_value,
                const std::string& range, const std::string& meaning) {
    record(key, type, default_value, range, meaning);
  }
  bool documenting() const { return docs_ != nullptr; }
  // A reader for a nested map (an absent key gives an empty reader with defaults).
  ConfigReader child(const std::string& key, const std::string& meaning);
  bool has(const std::string& key) const;
  // The raw node of a key, marked as used (for lists of objects). Undefined if absent.
  YAML::Node raw(const std::string& key);
  // Throws InputError for the first key in this map that no read() asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  // 1-based line of a key in the file, 0 if unknown (e.g. set with --set).
  int line_of(const std::string& key) const;
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const YAML::Node& node() const { return node_; }

 private:
  void record(const std::string& key, const std::string& type, const std::string& def,
              const std::string& range, const std::string& meaning);
  YAML::Node value_node(const std::string& key);
  [[noreturn]] void fail_check(const std::string& key, const std::string& value, const std::string& expected) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::vector<KeyDoc>* docs_;
  std::vector<std::string> used_;
  bool checking_ = false;  // see checking()
};

// check() of an option struct from its reader: runs read(checking reader, copy of options) and
// returns "" or the first violation ("path = value: expected ..."), so the ranges live only in
// the reader.
template <typename Options, typename Read>
std::string check_by_reader(const Options& options, const std::string& prefix, Read&& read) {
  Options copy = options;
  ConfigReader reader = ConfigReader::checking(prefix);
  try {
    read(reader, copy);
  } catch (const InputError& e) {
    return e.expected();
  }
  return "";
}

// The recorded values as a nested YAML map ("a.b" -> a: {b: value}). Reading an empty node into
// a filled struct records that struct's values as the defaults, so one list of read() calls
// validates, documents and writes a configuration (numbers to 10 significant digits).
YAML::Node key_docs_to_yaml(const std::vector<KeyDoc>& docs);
// A Markdown table of keys: | key | type | default | range | meaning |
std::string markdown_key_table(const std::vector<KeyDoc>& docs);
// Plain "key = value" lines of a resolved config (for `scenario check`).
std::string format_number(double v);

}  // namespace mcvo
