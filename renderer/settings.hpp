#pragma once
// The renderer's scenario sections: `scene` (scenes/scene_config.hpp), `sensor`, `render`,
// `lights`. Every key has a default, a range and a meaning (the same calls generate the key
// table in docs/renderer.md); unknown keys are rejected with file and line.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/config.hpp"
#include "scenes/scene_config.hpp"

namespace mcvo {
struct Scenario;
}

namespace mcvo::renderer {

// Physical sensor (EMVA 1288 linear model) and auto-exposure. See docs/renderer.md.
struct SensorOptions {
  double pixel_size_um = 3.45;       // pixel pitch
  double f_number = 2.8;
  double lens_transmission = 0.9;
  double qe_vis = 0.65;              // quantum efficiency eta, visible band (day, unlit)
  double qe_nir = 0.30;              // quantum efficiency eta at 850 nm (nir)
  double wavelength_vis_nm = 550;    // photon energy of the visible band
  double wavelength_nir_nm = 850;
  double full_well_e = 10500;        // saturation capacity (electrons)
  double read_noise_e = 2.5;         // temporal dark noise sigma_d without dark shot noise (e-)
  double dark_current_e_s = 8.0;     // mean dark current (e-/s)
  int adc_bits = 12;                 // 10..16
  double black_level_dn = 16;        // ADC offset (DN); subtracted before the 8-bit output
  double gamma = 1.0;                // 8-bit output = 255 * (linear)^(1/gamma); 1 = linear response
  double vignetting = 1.0;           // share of the natural cos^4 fall-off applied (0 = none)
  std::string exposure = "auto";     // auto | fixed
  double exposure_s = 0.005;         // fixed exposure time, and the auto start when not metered
  double gain_db = 0.0;              // fixed analog gain (0 dB = full well at ADC full scale)
  double ae_target = 0.35;           // auto: target mean of the output, fraction of full scale
  double ae_speed = 0.6;             // auto: share of the log error corrected per frame
  double ae_min_exposure_s = 10e-6;
  double ae_max_exposure_s = 0.030;  // motion-blur limit: night frames run into it
  double ae_max_gain_db = 24.0;      // 16x
  bool ae_meter_first_frame = true;  // frame 0 starts converged (as if the camera had been running)

  std::string check() const;
};

struct RenderOptions {
  int spp = 1;               // samples per pixel (stratified); 1 = the pixel-centre ray
  bool motion_blur = false;  // sample the trajectory across the exposure interval
  int motion_steps = 8;      // poses per exposure when blurring
  int threads = 0;           // 0 = all cores
  double shadow_bias_m = 2e-3;
  // SIMD paths (renderer/isa.hpp): auto = the best the CPU runs; MCVO_EMBREE_ISA and
  // MCVO_SHADING_ISA in the environment win over these.
  std::string embree_isa = "auto";   // auto | sse2 | sse4.2 | avx | avx2 | avx512 (Embree's isa= config)
  std::string shading_isa = "auto";  // auto | sse2 | avx2 | avx512 (our shading dispatch; same bytes on all)
  std::string check() const;
};

struct SunOptions {
  double elevation_deg = 40.0;
  double azimuth_deg = 135.0;        // from world +x towards +y
  double irradiance_w_m2 = 400.0;    // visible-band sun irradiance at normal incidence
  double sky_zenith_w_m2_sr = 12.0;  // sky radiance overhead
  double sky_horizon_w_m2_sr = 28.0; // sky radiance at the horizon
  double ground_albedo = 0.2;        // for the light bounced up from the ground
  double ao_min = 0.45;              // sky visibility at street level (canyon approximation)
  double ao_height_m = 6.0;          // height over which sky visibility rises to 1
  bool shadows = true;
};

struct NirOptions {
  int count = 4;                 // illuminators on the rig, evenly spread in yaw
  double yaw_offset_deg = 0.0;   // yaw of the first (0 = forward, body x)
  double radius_m = 0.4;         // distance from the rig axis
  double height_m = 1.3;         // above the ground
  double pitch_deg = -5.0;       // positive tilts down (slightly up: the road close by is bright anyway)
  double cone_deg = 30.0;        // half angle of full intensity
  double edge_deg = 30.0;        // smooth edge outside the cone
  double intensity_w_sr = 60.0;  // radiant intensity on the axis (850 nm)
  bool shadows = true;
};

struct StreetLightOptions {
  double intensity_w_sr = 10.0;      // city street lamps, visible band, on the axis (down)
  double cone_deg = 60.0;
  double edge_deg = 25.0;
  double cutoff_w_m2 = 0.003;        // a lamp's reach: where its irradiance falls below this
  double moon_irradiance_w_m2 = 0.004;  // faint moonlight (hemisphere term, no shadows)
  double night_sky_w_m2_sr = 2e-4;
  bool shadows = true;
};

struct LightsOptions {
  SunOptions sun;
  NirOptions nir;
  StreetLightOptions street;
  std::string check() const;
};

struct RenderSettings {
  scenes::SceneOptions scene;
  SensorOptions sensor;
  RenderOptions render;
  LightsOptions lights;
};

// sections: a map with optional `scene`, `sensor`, `render`, `lights` (other keys rejected).
// file names the scenario in errors; base_dir resolves relative mesh and texture paths.
RenderSettings read_render_settings(const YAML::Node& sections, const std::string& file,
                                    const std::string& base_dir, std::vector<KeyDoc>* docs = nullptr);
// From a loaded scenario (Scenario::renderer_sections); defined with the stream (needs sim).
RenderSettings read_render_settings(const Scenario& scenario, std::vector<KeyDoc>* docs = nullptr);
// Key docs of all four sections with their defaults.
std::vector<KeyDoc> render_key_docs();

}  // namespace mcvo::renderer
