#pragma once
// Shared pieces of the libFuzzer targets: a per-process scratch folder, writing the fuzzer's bytes
// as a file, splitting one input into parts, and the rule every target applies: mcvo::InputError
// is the expected answer to bad input, anything else escaping a parser is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <typeinfo>
#include <vector>

#include "core/error.hpp"

namespace mcvo::fuzz {

// A scratch folder for this process (under $TMPDIR or /tmp), removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/mcvo-fuzz-XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::filesystem::path p(buf.data());
    static std::filesystem::path to_remove;
    to_remove = p;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(to_remove, ec);
    });
    return p;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

// Splits at every line that is exactly `separator` ("\n%%\n" style): parts[0] is the text before the
// first separator line, and so on. The separator lines themselves are dropped.
inline std::vector<std::string> split_parts(std::string_view text, std::string_view separator = "%%") {
  std::vector<std::string> parts(1);
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    if (line == separator) {
      parts.emplace_back();
    } else {
      parts.back().append(line);
      if (!last) parts.back().push_back('\n');
    }
    if (last) break;
    pos = end + 1;
  }
  return parts;
}

// The lines of a text (without their '\n'), empty lines dropped.
inline std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    if (end > pos) out.emplace_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

// Runs f; InputError is the expected outcome of bad input. Any other exception is reported with its
// type and message and aborts, so libFuzzer records the input as a crash. MCVO_FUZZ_VERBOSE=1 in
// the environment prints each InputError (to check that the seeds are valid input).
template <typename F>
void expect_input_error(const char* what, F&& f) {
  try {
    f();
  } catch (const mcvo::InputError& e) {
    static const bool verbose = std::getenv("MCVO_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "%s: InputError: %s\n", what, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\n==FINDING== %s: unexpected exception %s: %s\n", what, typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "\n==FINDING== %s: unexpected non-std exception\n", what);
    std::abort();
  }
}

}  // namespace mcvo::fuzz
