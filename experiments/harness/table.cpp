#include "experiments/harness/table.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace mcvo::harness {
namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(trim(cur));
  return out;
}

}  // namespace

Table::Table(std::vector<std::string> columns) : columns_(std::move(columns)) {
  for (size_t i = 0; i < columns_.size(); ++i) index_[columns_[i]] = i;
}

Table Table::read_csv(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "a CSV file (not found)");
  // An ifstream opens a directory and reads nothing: that is no "empty file".
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "a CSV file (this is a directory)");
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "", "a readable CSV file (cannot open it)");
  Table t;
  t.file_ = path;
  std::string s;
  int n = 0;
  bool header = false;
  while (std::getline(f, s)) {
    ++n;
    const std::string ts = trim(s);
    if (ts.empty() || (ts[0] == '#' && header)) continue;
    if (!header) {
      std::string h = ts[0] == '#' ? ts.substr(1) : ts;
      t = Table(split_csv(h));
      t.file_ = path;
      for (const auto& c : t.columns_) {
        if (c.empty()) throw InputError(path, n, "header", "a CSV header without empty column names");
      }
      if (t.index_.size() != t.columns_.size()) {
        throw InputError(path, n, "header", "unique column names");
      }
      header = true;
      continue;
    }
    auto cells = split_csv(ts);
    if (cells.size() != t.columns_.size()) {
      throw InputError(path, n, "columns",
                       std::to_string(t.columns_.size()) + " cells like the header, got " +
                           std::to_string(cells.size()));
    }
    t.add_row(std::move(cells), n);
  }
  if (!header) throw InputError(path, 0, "", "a CSV table with a header row (file is empty)");
  return t;
}

size_t Table::col(const std::string& column) const {
  auto it = index_.find(column);
  if (it == index_.end()) {
    std::string have;
    for (const auto& c : columns_) have += (have.empty() ? "" : ",") + c;
    throw InputError(file_, 0, column, "a column named '" + column + "' (columns: " + have + ")");
  }
  return it->second;
}

std::optional<double> Table::number(size_t row, size_t c) const {
  const std::string& s = cells_[row][c];
  // The VO writes "nan" for indicators it has no value for (e.g. photometric rmse while lost).
  if (s.empty() || s == "nan" || s == "NaN" || s == "-nan") return std::nullopt;
  if (s == "true" || s == "True") return 1.0;
  if (s == "false" || s == "False") return 0.0;
  double v = 0.0;
  const char* b = s.data();
  if (*b == '+') ++b;
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) {
    throw InputError(file_, line(row), columns_[c], "a finite number, got '" + s + "'");
  }
  return v;
}

void Table::add_row(std::vector<std::string> cells, int line) {
  cells.resize(columns_.size());
  cells_.push_back(std::move(cells));
  lines_.push_back(line);
}

std::string Table::to_csv() const {
  std::string out;
  for (size_t i = 0; i < columns_.size(); ++i) out += (i ? "," : "") + columns_[i];
  out += '\n';
  for (const auto& r : cells_) {
    for (size_t i = 0; i < r.size(); ++i) out += (i ? "," : "") + r[i];
    out += '\n';
  }
  return out;
}

}  // namespace mcvo::harness
