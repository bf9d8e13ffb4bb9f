#pragma once
// Helpers shared by the unit tests of every module (header-only, test code only).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace mcvo::test {

#ifndef MCVO_SOURCE_DIR
#define MCVO_SOURCE_DIR "."
#endif

inline std::filesystem::path source_dir() { return MCVO_SOURCE_DIR; }
// ../shared beside the project root (read-only reference data).
inline std::filesystem::path shared_dir() { return source_dir().parent_path() / "shared"; }

// A fresh, empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "mcvo") {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            (tag + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
             std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream f(p);
  f << text;
}
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Expects fn() to throw InputError whose message contains every given fragment.
inline void expect_input_error(const std::function<void()>& fn,
                               std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "expected an InputError, nothing was thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& f : fragments) {
      EXPECT_NE(what.find(f), std::string::npos) << "message '" << what << "' lacks '" << f << "'";
    }
  }
}

// A docs page carries a generated section between "<!-- BEGIN GENERATED: <name> -->" and
// "<!-- END GENERATED: <name> -->" (a key table): it must equal what the code generates now.
// With MCVO_UPDATE_DOCS set, a differing section is rewritten instead (golden update on request).
inline void expect_generated_section(const std::filesystem::path& page, const std::string& name,
                                     const std::string& generated, const std::string& how_to_regenerate) {
  const std::string doc = read_text(page);
  const std::string begin = "<!-- BEGIN GENERATED: " + name + " -->\n", end = "<!-- END GENERATED: " + name + " -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << page << " lacks the marker " << begin;
  ASSERT_NE(b, std::string::npos) << page << " lacks the marker " << end;
  const std::string section = doc.substr(a + begin.size(), b - a - begin.size());
  if (std::getenv("MCVO_UPDATE_DOCS") && section != generated) {
    write_text(page, doc.substr(0, a + begin.size()) + generated + doc.substr(b));
    return;
  }
  EXPECT_EQ(section, generated) << page << ": regenerate with " << how_to_regenerate
                                << " (paste between the markers) or run this test with MCVO_UPDATE_DOCS=1";
}

}  // namespace mcvo::test
