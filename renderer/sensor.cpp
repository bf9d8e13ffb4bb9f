#include "renderer/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace mcvo::renderer {
namespace {

constexpr double kPlanck = 6.62607015e-34;
constexpr double kLightSpeed = 299792458.0;

// Approximately standard normal from one 64-bit hash: the sum of its eight bytes (Irwin-Hall
// with n = 8), centred and scaled to unit variance exactly. Branch-free integer work instead of
// log/cos per pixel; bounded at +-4.9 sigma, excess kurtosis -0.15 (docs/renderer.md).
inline float byte_sum_normal(uint64_t h) {
  uint64_t s = (h & 0x00FF00FF00FF00FFULL) + ((h >> 8) & 0x00FF00FF00FF00FFULL);
  s += s >> 16;
  s += s >> 32;
  // Each byte: mean 127.5, variance (256^2 - 1) / 12; eight of them: mean 1020, variance 43690.
  constexpr float kInvSd = 0.0047841716f;  // 1 / sqrt(43690)
  return (static_cast<float>(s & 0xFFFF) - 1020.0f) * kInvSd;
}

// Poisson sample of mean lambda < 40 by exact inversion of the CDF with the uniform u.
int poisson_small(float lambda, double u) {
  double p = std::exp(-static_cast<double>(lambda)), cdf = p;
  int k = 0;
  while (u > cdf && k < 200) {
    ++k;
    p *= lambda / k;
    cdf += p;
  }
  return k;
}

typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));

// Per-image constants of the pixel model.
struct PixelModel {
  float e_per_L = 0;   // mean electrons per unit radiance (vignette 1) for this exposure
  float mu_d = 0;      // dark electrons
  float var_r = 0;     // read noise variance (e-^2)
  float sigma_r = 0;
  float full_well = 0;
  float black = 0, k = 0, max_dn = 0;
};

// Raw DN of one pixel from its mean signal electrons and its 64-bit noise hash.
inline float pixel_dn(const PixelModel& m, float mu_e, uint64_t h) {
  const float mu = std::max(mu_e, 0.0f) + m.mu_d;
  float electrons;
  if (mu < 40.0f) {
    // Exact Poisson (inversion) from the hash's top bits, read noise from a second hash.
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    electrons = std::min(static_cast<float>(poisson_small(mu, u)), m.full_well) +
                m.sigma_r * byte_sum_normal(mix64(h ^ 0x632BE59BD9B4E019ULL));
  } else {
    // Shot and read noise as one normal draw (variance mu + sigma_r^2), then the full well.
    electrons = std::min(mu + std::sqrt(mu + m.var_r) * byte_sum_normal(h), m.full_well);
  }
  // Round half up after clamping (no libm call per pixel).
  const float y = std::clamp(m.black + m.k * electrons, 0.0f, m.max_dn);
  return static_cast<float>(static_cast<int>(y + 0.5f));
}

// Noise hash of pixel i of the image keyed frame_key.
inline uint64_t pixel_hash(uint64_t frame_key, size_t i) {
  return mix64(frame_key ^ (static_cast<uint64_t>(i) * 0xD6E8FEB86659FD93ULL));
}

}  // namespace


Sensor::Sensor(const SensorOptions& o, Band band) : o_(o) {
  const double lambda = (band == Band::kNir ? o.wavelength_nir_nm : o.wavelength_vis_nm) * 1e-9;
  eta_ = band == Band::kNir ? o.qe_nir : o.qe_vis;
  const double area = std::pow(o.pixel_size_um * 1e-6, 2);
  const double photon_j = kPlanck * kLightSpeed / lambda;
  // Camera equation: image-plane irradiance of a scene radiance L on the axis.
  const double e_sensor_per_L = M_PI * o.lens_transmission / (4.0 * o.f_number * o.f_number);
  e_per_L_s_ = eta_ * e_sensor_per_L * area / photon_j;
  max_dn_ = std::pow(2.0, o.adc_bits) - 1.0;
  k0_ = (max_dn_ - o.black_level_dn) / o.full_well_e;
}

static PixelModel make_model(const SensorOptions& o, double e_per_L_s, double k0, double max_dn, const Exposure& e) {
  PixelModel m;
  m.e_per_L = static_cast<float>(e_per_L_s * e.time_s);
  m.mu_d = static_cast<float>(o.dark_current_e_s * e.time_s);
  m.var_r = static_cast<float>(o.read_noise_e * o.read_noise_e);
  m.sigma_r = static_cast<float>(o.read_noise_e);
  m.full_well = static_cast<float>(o.full_well_e);
  m.black = static_cast<float>(o.black_level_dn);
  m.k = static_cast<float>(k0 * e.gain);
  m.max_dn = static_cast<float>(max_dn);
  return m;
}

double Sensor::raw_dn(double radiance, double vignette, const Exposure& e, uint64_t key) const {
  const PixelModel m = make_model(o_, e_per_L_s_, k0_, max_dn_, e);
  return pixel_dn(m, static_cast<float>(radiance) * static_cast<float>(vignette) * m.e_per_L, mix64(key));
}

uint8_t Sensor::to_8bit(double dn) const {
  double v = (dn - o_.black_level_dn) / (max_dn_ - o_.black_level_dn);
  v = std::clamp(v, 0.0, 1.0);
  if (o_.gamma != 1.0) v = std::pow(v, 1.0 / o_.gamma);
  return static_cast<uint8_t>(std::lround(255.0 * v));
}

void Sensor::expose(const ImageF& radiance, const std::vector<float>& vignette, const Exposure& e, uint64_t frame_key,
                    Image8* out, std::vector<uint16_t>* raw) const {
  *out = Image8(radiance.width, radiance.height);
  if (raw) raw->assign(radiance.data.size(), 0);
  // An 8-bit lookup for the response curve of every DN value.
  std::vector<uint8_t> lut(static_cast<size_t>(max_dn_) + 1);
  for (size_t d = 0; d < lut.size(); ++d) lut[d] = to_8bit(static_cast<double>(d));
  const int h = radiance.height, w = radiance.width;
  const PixelModel m = make_model(o_, e_per_L_s_, k0_, max_dn_, e);
  // Chunks of a row in passes: per-pixel hashes and normal draws (scalar 64-bit integer work),
  // the shot + read noise model of pixel_dn() for every pixel (float, branch-free, 4 lanes),
  // then pixel_dn() itself where the mean is below 40 electrons (exact Poisson), then the 8-bit
  // lookup. The same operations as calling pixel_dn() per pixel, so the same bytes; raw pointers
  // because byte stores may alias everything a lambda captures by reference.
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 8), [&](const tbb::blocked_range<int>& rows) {
    const PixelModel pm = m;
    const float* rad = radiance.data.data();
    const float* vig = vignette.empty() ? nullptr : vignette.data();
    uint8_t* out8 = out->data.data();
    uint16_t* raw16 = raw ? raw->data() : nullptr;
    const uint8_t* to8 = lut.data();
    constexpr int kChunk = 64;
    alignas(64) float mu_e[kChunk], nrm[kChunk];
    alignas(64) int dn[kChunk];
    uint64_t hs[kChunk];
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x0 = 0; x0 < w; x0 += kChunk) {
        const int n = std::min(kChunk, w - x0);
        const size_t i0 = static_cast<size_t>(y) * w + x0;
        for (int j = 0; j < n; ++j) {
          const float v = vig ? vig[i0 + j] : 1.0f;
          mu_e[j] = rad[i0 + j] * v * pm.e_per_L;
          hs[j] = pixel_hash(frame_key, i0 + j);
          nrm[j] = byte_sum_normal(hs[j]);
        }
        for (int j = n; j < kChunk; ++j) mu_e[j] = 1e9f, nrm[j] = 0.0f;  // padding: not "small"
        v4i small = {};
        for (int j = 0; j < kChunk; j += 4) {
          v4f e, z;
          std::memcpy(&e, mu_e + j, sizeof e);
          std::memcpy(&z, nrm + j, sizeof z);
          const v4f mu = (e < 0.0f ? v4f{} : e) + pm.mu_d;
          small |= mu < 40.0f;
          const v4f a = mu + __builtin_ia32_sqrtps(mu + pm.var_r) * z;
          const v4f electrons = pm.full_well < a ? v4f{} + pm.full_well : a;
          const v4f yv = pm.black + pm.k * electrons;
          const v4f yc = yv < 0.0f ? v4f{} : (pm.max_dn < yv ? v4f{} + pm.max_dn : yv);
          const v4i d = __builtin_convertvector(yc + 0.5f, v4i);
          std::memcpy(dn + j, &d, sizeof d);
        }
        if (small[0] | small[1] | small[2] | small[3])
          for (int j = 0; j < n; ++j)
            if ((mu_e[j] < 0.0f ? 0.0f : mu_e[j]) + pm.mu_d < 40.0f)
              dn[j] = static_cast<int>(pixel_dn(pm, mu_e[j], hs[j]));
        for (int j = 0; j < n; ++j) out8[i0 + j] = to8[dn[j]];
        if (raw16)
          for (int j = 0; j < n; ++j) raw16[i0 + j] = static_cast<uint16_t>(dn[j]);
      }
  });
}

double Sensor::predicted_mean(const ImageF& radiance, const std::vector<float>& vignette, double time_gain) const {
  double sum = 0;
  size_t n = 0;
  const double scale = e_per_L_s_ * time_gain * k0_;
  for (size_t i = 0; i < radiance.data.size(); i += 7) {
    const double v = vignette.empty() ? 1.0 : vignette[i];
    const double dn = std::min(o_.black_level_dn + scale * radiance.data[i] * v, max_dn_);
    sum += to_8bit(dn) / 255.0;
    ++n;
  }
  return n ? sum / n : 0.0;
}

double mean_fraction(const Image8& image) {
  uint64_t s = 0;
  for (uint8_t v : image.data) s += v;
  return image.data.empty() ? 0.0 : static_cast<double>(s) / (255.0 * image.data.size());
}

AutoExposure::AutoExposure(const SensorOptions& o) : o_(o) {
  e_.time_s = o.exposure_s;
  e_.gain = std::pow(10.0, o.gain_db / 20.0);
}

Exposure AutoExposure::split(double time_gain) const {
  const double max_gain = std::pow(10.0, o_.ae_max_gain_db / 20.0);
  Exposure e;
  e.time_s = std::clamp(time_gain, o_.ae_min_exposure_s, o_.ae_max_exposure_s);
  e.gain = std::clamp(time_gain / e.time_s, 1.0, max_gain);
  return e;
}

void AutoExposure::meter(const Sensor& sensor, const ImageF& radiance, const std::vector<float>& vignette) {
  // Bisection in log(time x gain) on the noise-free predicted mean (monotonic in exposure).
  const double max_tg = o_.ae_max_exposure_s * std::pow(10.0, o_.ae_max_gain_db / 20.0);
  double lo = std::log(o_.ae_min_exposure_s), hi = std::log(max_tg);
  if (sensor.predicted_mean(radiance, vignette, max_tg) < o_.ae_target) {
    e_ = split(max_tg);
    return;
  }
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (sensor.predicted_mean(radiance, vignette, std::exp(mid)) < o_.ae_target) lo = mid;
    else hi = mid;
  }
  e_ = split(std::exp(0.5 * (lo + hi)));
}

void AutoExposure::update(double measured_mean) {
  // Proportional control in log space, at most a factor 4 per frame.
  const double m = std::max(measured_mean, 1e-3);
  const double step = std::clamp(std::pow(o_.ae_target / m, o_.ae_speed), 0.25, 4.0);
  e_ = split(e_.time_s * e_.gain * step);
}

}  // namespace mcvo::renderer
