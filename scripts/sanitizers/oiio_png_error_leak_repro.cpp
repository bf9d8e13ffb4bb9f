// OpenImageIO 2.4 leaks the error text of a PNG whose data ends early: its libpng read callback
// calls ImageInput::geterror() and libpng's error handler then longjmps over the destructor of
// the returned std::string. No mcvo code here. Build and run (scripts/sanitizers/README.md):
//   g++ -std=c++20 -g -fsanitize=address oiio_png_error_leak_repro.cpp -lOpenImageIO -lOpenImageIO_Util
//   head -c 60 some.png > bad.png && ASAN_OPTIONS=detect_leaks=1 ./a.out bad.png   # 31 bytes leaked
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  auto in = OIIO::ImageInput::open(argv[1]);
  if (!in) {
    std::printf("open failed: %s\n", OIIO::geterror().c_str());
    return 0;
  }
  std::vector<unsigned char> buf(in->spec().image_bytes());
  if (!in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT8, buf.data()))
    std::printf("read failed: %s\n", in->geterror().c_str());
  return 0;
}
