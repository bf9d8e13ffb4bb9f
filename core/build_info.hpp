#pragma once
// The identity of this binary: what every result records so that it can be traced to the code
// that made it (run.json, render.json, job.json, eval JSON, sweep summaries, reports, --version).
// The git state is captured at BUILD time (cmake/build_identity.cmake, rerun by every build), not
// read from the source tree when a result is written: the tree may have moved on since the build.
#include <string>

namespace mcvo {

struct BuildInfo {
  std::string commit;       // short hash of HEAD when built, "unknown" without git
  std::string commit_full;  // full hash, "unknown" without git
  bool dirty = false;       // tracked files differed from HEAD when built
  std::string diff_hash;    // first 10 hex digits of SHA-1(git diff HEAD) when dirty, else ""
  std::string build_type;   // CMAKE_BUILD_TYPE ("Release", "Debug", ...)
  std::string compiler;     // "GNU 12.2.0"
  std::string cxx_flags;    // the build type's flags (CMAKE_CXX_FLAGS + CMAKE_CXX_FLAGS_<TYPE>)
  bool native = false;      // built with MCVO_NATIVE=ON (-march=native)
  bool assertions = false;  // NDEBUG not defined
  // The ISA the compiler could assume for code without its own dispatch (the VO, Eigen): sse2
  // unless -march=native. The renderer's run-time SIMD choices (Embree kernels, shading
  // dispatch) are per run and are recorded beside this in render.json.
  std::string baseline_isa;

  // "f745287" or "f745287-dirty.1a2b3c4d5e": the source the binary was built from.
  std::string source() const;
  // One string that differs between binaries that can give different results: source, build
  // type, compiler, flags and baseline ISA. A resumed sweep reuses a job only when it matches.
  std::string id() const;
};

// This binary's identity (computed once).
const BuildInfo& build_info();

}  // namespace mcvo
