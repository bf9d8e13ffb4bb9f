#include "core/build_info.hpp"

// Generated at build time into the build folder (cmake/build_identity.cmake).
namespace mcvo::build_generated {
extern const char* const kGitCommit;
extern const char* const kGitCommitFull;
extern const bool kGitDirty;
extern const char* const kGitDiffHash;
}  // namespace mcvo::build_generated

#ifndef MCVO_BUILD_TYPE
#define MCVO_BUILD_TYPE "unknown"
#endif
#ifndef MCVO_COMPILER
#define MCVO_COMPILER "unknown"
#endif
#ifndef MCVO_CXX_FLAGS
#define MCVO_CXX_FLAGS ""
#endif
#ifndef MCVO_NATIVE_BUILD
#define MCVO_NATIVE_BUILD 0
#endif

namespace mcvo {
namespace {

const char* baseline_isa_of_this_build() {
#if defined(__AVX512F__)
  return "avx512";
#elif defined(__AVX2__)
  return "avx2";
#elif defined(__AVX__)
  return "avx";
#elif defined(__SSE4_2__)
  return "sse4.2";
#else
  return "sse2";
#endif
}

}  // namespace

std::string BuildInfo::source() const {
  if (!dirty) return commit;
  return commit + "-dirty" + (diff_hash.empty() ? "" : "." + diff_hash);
}

std::string BuildInfo::id() const {
  std::string flags = cxx_flags;
  while (!flags.empty() && flags.back() == ' ') flags.pop_back();
  while (!flags.empty() && flags.front() == ' ') flags.erase(flags.begin());
  return source() + " (" + build_type + ", " + compiler + (flags.empty() ? "" : " " + flags) + ", baseline " +
         baseline_isa + (assertions ? ", assertions on" : "") + ")";
}

const BuildInfo& build_info() {
  static const BuildInfo info = [] {
    BuildInfo b;
    b.commit = build_generated::kGitCommit;
    b.commit_full = build_generated::kGitCommitFull;
    b.dirty = build_generated::kGitDirty;
    b.diff_hash = build_generated::kGitDiffHash;
    b.build_type = MCVO_BUILD_TYPE;
    b.compiler = MCVO_COMPILER;
    b.cxx_flags = MCVO_CXX_FLAGS;
    b.native = MCVO_NATIVE_BUILD != 0;
#ifdef NDEBUG
    b.assertions = false;
#else
    b.assertions = true;
#endif
    b.baseline_isa = baseline_isa_of_this_build();
    return b;
  }();
  return info;
}

}  // namespace mcvo
