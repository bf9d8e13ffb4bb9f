#pragma once
// BuildInfo as the "binary" object of every JSON result (header-only: core itself does not
// depend on nlohmann_json; the CLI and the runner do).
#include <nlohmann/json.hpp>

#include "core/build_info.hpp"

namespace mcvo {

inline nlohmann::json build_info_json(const BuildInfo& b = build_info()) {
  return {{"id", b.id()},
          {"commit", b.commit},
          {"commit_full", b.commit_full},
          {"dirty", b.dirty},
          {"diff_hash", b.diff_hash},
          {"build_type", b.build_type},
          {"compiler", b.compiler},
          {"cxx_flags", b.cxx_flags},
          {"native", b.native},
          {"assertions", b.assertions},
          {"baseline_isa", b.baseline_isa}};
}

// The inverse, for a "binary" object read back (a job record, `mcvo version --json` of another
// executable). Missing fields stay at their defaults; an empty id means "unknown binary".
inline BuildInfo build_info_from_json(const nlohmann::json& j) {
  BuildInfo b;
  if (!j.is_object()) return b;
  auto str = [&](const char* k) { return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string(); };
  auto flag = [&](const char* k) { return j.contains(k) && j[k].is_boolean() && j[k].get<bool>(); };
  b.commit = str("commit");
  b.commit_full = str("commit_full");
  b.dirty = flag("dirty");
  b.diff_hash = str("diff_hash");
  b.build_type = str("build_type");
  b.compiler = str("compiler");
  b.cxx_flags = str("cxx_flags");
  b.native = flag("native");
  b.assertions = flag("assertions");
  b.baseline_isa = str("baseline_isa");
  return b;
}

}  // namespace mcvo
