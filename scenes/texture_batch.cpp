// shade_surfaces(): baseline (SSE2, 4 lanes) and AVX2 (8 lanes) builds of
// texture_batch_impl.hpp, chosen once by the CPU. Both give the bytes of shade_surface().
#define MCVO_BATCH_NS sse2
#define MCVO_BATCH_WIDTH 4
#include "scenes/texture_batch_impl.hpp"

namespace mcvo::scenes {

namespace avx2 {
void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch);  // texture_batch_avx2.cpp
}

bool shade_surfaces_avx2_available() {
  static const bool ok = __builtin_cpu_supports("avx2");
  return ok;
}

void shade_surfaces_variant(const ShadingScene& scene, SurfaceBatch* batch, bool avx2) {
  if (avx2 && shade_surfaces_avx2_available()) avx2::shade_surfaces(scene, batch);
  else sse2::shade_surfaces(scene, batch);
}

void shade_surfaces(const ShadingScene& scene, SurfaceBatch* batch) {
  static const bool avx2 = shade_surfaces_avx2_available();
  if (avx2) avx2::shade_surfaces(scene, batch);
  else sse2::shade_surfaces(scene, batch);
}

}  // namespace mcvo::scenes
