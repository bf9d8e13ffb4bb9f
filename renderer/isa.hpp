#pragma once
// Which SIMD paths the renderer runs: Embree's traversal kernels (its `isa=` device config) and
// our own shading dispatch (scenes::shade_surfaces_variant). Both default to the best the CPU
// has; a scenario (render.embree_isa, render.shading_isa) or the environment (MCVO_EMBREE_ISA,
// MCVO_SHADING_ISA, which win over the scenario) can force a lower one, so that tests on one
// machine cover CPUs without AVX-512 or AVX2.
#include <string>
#include <vector>

#include "core/cpu.hpp"  // cpu_model_name(), named beside the ISAs

namespace mcvo::renderer {

struct RenderOptions;

// Names accepted for each setting, lowest first ("auto" = the best the CPU runs).
const std::vector<std::string>& embree_isa_names();   // auto sse2 sse4.2 avx avx2 avx512
const std::vector<std::string>& shading_isa_names();  // auto sse2 avx2 avx512

// Whether this CPU runs the named ISA (Embree's feature sets: avx2 = AVX2 + FMA + BMI1/2,
// avx512 = AVX-512 F/CD/DQ/BW/VL). "auto" is always supported.
bool cpu_supports_isa(const std::string& name);
// The best of sse2 .. avx512 this CPU runs.
std::string cpu_best_isa();
// (The ISA the compiler could assume for code without its own dispatch is the build identity's
// BuildInfo::baseline_isa, core/build_info.hpp.)

struct IsaChoice {
  std::string embree;     // requested Embree ISA, resolved: never "auto"
  std::string shading;    // our shading dispatch: sse2 | avx2 | avx512
  int shading_level = 0;  // 0 sse2, 1 avx2, 2 avx512 (scenes::shade_surfaces_variant)
  std::string embree_source, shading_source;  // "cpu", "render.embree_isa" or "MCVO_EMBREE_ISA", ...
  // Embree device config ("" when auto: Embree picks the best it was built with).
  std::string embree_config() const;
  // One line for reports: "embree avx2 (MCVO_EMBREE_ISA), shading avx2 (cpu), CPU best avx512".
  std::string summary() const;
};

// Resolves the options and the environment (env_* may be null: unset). Throws InputError
// naming the environment variable or the key for an unknown name or an ISA the CPU lacks.
IsaChoice resolve_isa(const RenderOptions& options, const char* env_embree, const char* env_shading,
                      const std::string& file = "scenario");
// The same, reading MCVO_EMBREE_ISA and MCVO_SHADING_ISA from the environment.
IsaChoice resolve_isa(const RenderOptions& options, const std::string& file = "scenario");

}  // namespace mcvo::renderer
