// shade_surfaces(): baseline (SSE2, 4 lanes), AVX2 (8 lanes) and AVX-512 (16 lanes) builds of
// texture_batch_impl.hpp, chosen once by the CPU. All give the bytes of shade_surface().
#define MCVO_BATCH_NS sse2
#define MCVO_BATCH_WIDTH 4
#include "scenes/texture_batch_impl.hpp"

namespace mcvo::scenes {

namespace avx2 {
void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch);  // texture_batch_avx2.cpp
}
namespace avx512 {
void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch);  // texture_batch_avx512.cpp
}

int shade_surfaces_level() {
  static const int level = [] {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("fma"))
      return 2;
    if (__builtin_cpu_supports("avx2")) return 1;
    return 0;
  }();
  return level;
}

void shade_surfaces_variant(const ShadingScene& scene, SurfaceBatch* batch, int level) {
  level = std::min(level, shade_surfaces_level());
  if (level >= 2) avx512::shade_surfaces(scene, batch);
  else if (level == 1) avx2::shade_surfaces(scene, batch);
  else sse2::shade_surfaces(scene, batch);
}

void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch) {
  static const int level = shade_surfaces_level();
  if (level >= 2) avx512::shade_surfaces(scene, batch);
  else if (level == 1) avx2::shade_surfaces(scene, batch);
  else sse2::shade_surfaces(scene, batch);
}

}  // namespace mcvo::scenes
