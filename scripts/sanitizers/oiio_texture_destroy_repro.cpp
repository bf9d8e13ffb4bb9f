// Reproducer for the one ASan report switched off in scripts/check-sanitizers (README.md here):
// OpenImageIO's documented create/destroy pair of a private TextureSystem, nothing else.
//   g++ -std=c++20 -g -fsanitize=address oiio_texture_destroy_repro.cpp -lOpenImageIO -o repro
//   ./repro private     # 2.4.7: new-delete-type-mismatch in TextureSystem::destroy
//   ./repro own-cache   # the same with a caller-owned ImageCache
//   ./repro shared      # clean (the shared texture system is never freed)
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "private";
  if (mode == "private") {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    OIIO::TextureSystem::destroy(ts);
  } else if (mode == "own-cache") {
    OIIO::ImageCache* ic = OIIO::ImageCache::create(false);
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false, ic);
    OIIO::TextureSystem::destroy(ts);
    OIIO::ImageCache::destroy(ic);
  } else if (mode == "shared") {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(true);
    OIIO::TextureSystem::destroy(ts);
  } else {
    std::fprintf(stderr, "usage: repro private|own-cache|shared\n");
    return 2;
  }
  std::printf("%s: done\n", mode.c_str());
  return 0;
}
