#include "renderer/isa.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"
#include "renderer/settings.hpp"
#include "scenes/texture.hpp"

namespace mcvo::renderer {

const std::vector<std::string>& embree_isa_names() {
  static const std::vector<std::string> names = {"auto", "sse2", "sse4.2", "avx", "avx2", "avx512"};
  return names;
}

const std::vector<std::string>& shading_isa_names() {
  static const std::vector<std::string> names = {"auto", "sse2", "avx2", "avx512"};
  return names;
}

bool cpu_supports_isa(const std::string& name) {
  __builtin_cpu_init();
  if (name == "auto" || name == "sse2") return true;
  if (name == "sse4.2") return __builtin_cpu_supports("sse4.2");
  if (name == "avx") return __builtin_cpu_supports("avx");
  if (name == "avx2")
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
           __builtin_cpu_supports("bmi2");
  if (name == "avx512")
    return cpu_supports_isa("avx2") && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  return false;
}

std::string cpu_best_isa() {
  const std::vector<std::string>& names = embree_isa_names();
  for (auto it = names.rbegin(); it != names.rend(); ++it)
    if (*it != "auto" && cpu_supports_isa(*it)) return *it;
  return "sse2";
}

std::string IsaChoice::summary() const {
  return "embree " + embree + " (" + embree_source + "), shading " + shading + " (" + shading_source +
         "), CPU best " + cpu_best_isa();
}

std::string IsaChoice::embree_config() const { return embree_source == "cpu" ? "" : "isa=" + embree; }

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : "|") + n;
  return s;
}

// The requested name (the environment wins over the option), checked against the names and the CPU.
template <class Supports>
std::string pick(const std::string& option, const char* env, const std::string& key, const char* env_name,
                 const std::vector<std::string>& names, Supports supports, const std::string& best,
                 const std::string& file, std::string* source) {
  const bool from_env = env != nullptr && *env != '\0';
  const std::string name = from_env ? env : option;
  const std::string where = from_env ? std::string(env_name) : file;
  const std::string what = from_env ? std::string(env_name) : key;
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw InputError(where, 0, what, "one of " + joined(names) + ", got '" + name + "'");
  if (!supports(name))
    throw InputError(where, 0, what, "an ISA this CPU runs (its best is " + best + "), got '" + name + "'");
  *source = name == "auto" ? "cpu" : what;
  return name;
}

}  // namespace

IsaChoice resolve_isa(const RenderOptions& options, const char* env_embree, const char* env_shading,
                      const std::string& file) {
  IsaChoice c;
  const std::string best = cpu_best_isa();
  c.embree = pick(options.embree_isa, env_embree, "render.embree_isa", "MCVO_EMBREE_ISA", embree_isa_names(),
                  cpu_supports_isa, best, file, &c.embree_source);
  if (c.embree == "auto") c.embree = best;
  // The shading dispatch has its own CPU test (scenes::shade_surfaces_level: avx512 also needs FMA).
  const std::vector<std::string>& levels = shading_isa_names();  // index = level + 1
  const int cpu_level = scenes::shade_surfaces_level();
  const auto level_of = [&](const std::string& n) {
    return n == "auto" ? cpu_level : static_cast<int>(std::find(levels.begin(), levels.end(), n) - levels.begin()) - 1;
  };
  const std::string shading = pick(options.shading_isa, env_shading, "render.shading_isa", "MCVO_SHADING_ISA", levels,
                                   [&](const std::string& n) { return level_of(n) <= cpu_level; },
                                   levels[cpu_level + 1], file, &c.shading_source);
  c.shading_level = level_of(shading);
  c.shading = levels[c.shading_level + 1];
  return c;
}

IsaChoice resolve_isa(const RenderOptions& options, const std::string& file) {
  return resolve_isa(options, std::getenv("MCVO_EMBREE_ISA"), std::getenv("MCVO_SHADING_ISA"), file);
}

}  // namespace mcvo::renderer
