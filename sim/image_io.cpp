#include "sim/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <vector>
#include <stdexcept>

#include "core/error.hpp"

namespace mcvo {
namespace {

template <typename P>
void write_mono(const std::string& path, const ImageT<P>& image, OIIO::TypeDesc type, const char* compression) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot create an image writer for " + path + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(image.width, image.height, 1, type);
  if (compression) spec.attribute("compression", compression);
  if (!out->open(path, spec) || !out->write_image(type, image.data.data()) || !out->close())
    throw std::runtime_error("cannot write " + path + ": " + out->geterror());
}

constexpr int kMaxSide = 16384;

// OpenImageIO's error text may span lines and repeat itself: one line, each part once.
std::string one_line(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (!line.empty() && std::find(parts.begin(), parts.end(), line) == parts.end()) parts.push_back(line);
  }
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out.empty() ? "unknown reason" : out;
}

// libpng, called by OpenImageIO, prints its own "libpng error: ..." lines on stderr around the one
// error we report; fd 2 points at /dev/null while an image is opened and decoded. One reader at a
// time holds it (the redirection is process-wide).
class QuietStderr {
 public:
  QuietStderr() : lock_(mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

template <typename P>
ImageT<P> read_mono(const std::string& path, OIIO::TypeDesc type) {
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "", "image file not found");
  if (std::filesystem::is_directory(path)) throw InputError(path, 0, "", "is a directory; expected an image file");
  const QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, 0, "", "cannot read the image: " + one_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  // A corrupt header may claim any size; refuse before allocating for it.
  if (w < 1 || h < 1 || nc < 1 || w > kMaxSide || h > kMaxSide || nc > 4)
    throw InputError(path, 0, "", "an image of 1 to " + std::to_string(kMaxSide) + " pixels a side with 1 to 4 channels; "
                     "its header says " + std::to_string(w) + "x" + std::to_string(h) + " with " + std::to_string(nc) +
                     " channels");
  std::vector<P> buf(static_cast<size_t>(w) * h * nc);
  if (!in->read_image(0, 0, 0, nc, type, buf.data()))
    throw InputError(path, 0, "", "cannot decode the image: " + one_line(in->geterror()));
  ImageT<P> out(w, h);
  for (size_t i = 0; i < out.data.size(); ++i) {
    if (nc >= 3) {
      const double v = 0.299 * buf[i * nc] + 0.587 * buf[i * nc + 1] + 0.114 * buf[i * nc + 2];
      out.data[i] = static_cast<P>(std::is_integral_v<P> ? std::lround(v) : v);
    } else {
      out.data[i] = buf[i * nc];
    }
  }
  return out;
}

}  // namespace

void write_png8(const std::string& path, const Image8& image) {
  write_mono(path, image, OIIO::TypeDesc::UINT8, nullptr);
}
void write_exr_float(const std::string& path, const ImageF& image) {
  write_mono(path, image, OIIO::TypeDesc::FLOAT, "zip");
}
Image8 read_image8(const std::string& path) { return read_mono<uint8_t>(path, OIIO::TypeDesc::UINT8); }
ImageF read_image_float(const std::string& path) { return read_mono<float>(path, OIIO::TypeDesc::FLOAT); }

std::pair<int, int> read_image_size(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, 0, "", "image file not found");
  if (std::filesystem::is_directory(path)) throw InputError(path, 0, "", "is a directory; expected an image file");
  const QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, 0, "", "cannot read the image: " + one_line(OIIO::geterror()));
  return {in->spec().width, in->spec().height};
}

}  // namespace mcvo
