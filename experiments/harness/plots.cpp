#include "experiments/harness/plots.hpp"

#include <cstdlib>
#include <filesystem>

#include "core/fs.hpp"

#ifndef MCVO_SOURCE_DIR
#define MCVO_SOURCE_DIR ""
#endif

namespace mcvo::harness {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPython = "/usr/bin/python3";

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}
}  // namespace

std::string plot_script_dir() {
  const fs::path src = fs::path(MCVO_SOURCE_DIR) / "experiments" / "plots";
  if (!std::string(MCVO_SOURCE_DIR).empty() && fs::is_directory(src)) return src.string();
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  for (p = p.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (fs::is_directory(p / "experiments" / "plots")) return (p / "experiments" / "plots").string();
  }
  return "";
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* note) {
  auto fail = [&](const std::string& why) {
    if (note) *note = "plots skipped: " + why;
    return false;
  };
  if (!fs::exists(kPython)) return fail(std::string(kPython) + " not found");
  if (run_shell(std::string(kPython) + " -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    return fail(std::string("matplotlib is not importable by ") + kPython);
  }
  const std::string dir = plot_script_dir();
  if (dir.empty() || !fs::exists(fs::path(dir) / script)) return fail("script " + script + " not found");
  std::string cmd = std::string(kPython) + " " + quote((fs::path(dir) / script).string());
  for (const auto& a : args) cmd += " " + quote(a);
  const int rc = run_shell(cmd);  // not std::system: see core/fs.hpp
  if (rc != 0) return fail(script + " exited with status " + std::to_string(rc) + " (command: " + cmd + ")");
  if (note) note->clear();
  return true;
}

}  // namespace mcvo::harness
