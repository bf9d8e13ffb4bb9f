#include "renderer/settings.hpp"

#include <sstream>

#include "core/error.hpp"
#include "renderer/isa.hpp"

namespace mcvo::renderer {
namespace {

void read_sensor(ConfigReader& r, SensorOptions& s) {
  r.read("pixel_size_um", s.pixel_size_um, "pixel pitch (micrometres)", 0.5, 50);
  r.read("f_number", s.f_number, "lens f-number N (sensor irradiance = pi L T / (4 N^2))", 0.5, 64);
  r.read("lens_transmission", s.lens_transmission, "lens transmission T", 0.01, 1);
  r.read("qe_vis", s.qe_vis, "quantum efficiency eta, visible band (day, unlit)", 0.001, 1);
  r.read("qe_nir", s.qe_nir, "quantum efficiency eta at 850 nm (nir)", 0.001, 1);
  r.read("wavelength_vis_nm", s.wavelength_vis_nm, "wavelength for the visible band's photon energy", 300, 1100);
  r.read("wavelength_nir_nm", s.wavelength_nir_nm, "wavelength for the NIR band's photon energy", 300, 1100);
  r.read("full_well_e", s.full_well_e, "saturation capacity (electrons)", 100, 1e7);
  r.read("read_noise_e", s.read_noise_e, "temporal dark noise sigma_d, without dark-current shot noise (e-)", 0, 1000);
  r.read("dark_current_e_s", s.dark_current_e_s, "mean dark current (e-/s)", 0, 1e6);
  r.read("adc_bits", s.adc_bits, "ADC resolution", 8, 16);
  r.read("black_level_dn", s.black_level_dn, "ADC offset in DN (subtracted for the 8-bit output)", 0, 4096);
  r.read("gamma", s.gamma, "response curve: out = 255 (linear)^(1/gamma); 1 = linear", 0.2, 5);
  r.read("vignetting", s.vignetting, "share of the natural cos^4 fall-off applied (0 = none)", 0, 1);
  r.read("exposure", s.exposure, "exposure control", {"auto", "fixed"});
  r.read("exposure_s", s.exposure_s, "fixed exposure time; auto: start value when frame 0 is not metered", 1e-7, 10);
  r.read("gain_db", s.gain_db, "fixed analog gain (0 dB: full well at ADC full scale)", 0, 48);
  r.read("ae_target", s.ae_target, "auto: target mean output (fraction of full scale)", 0.01, 0.95);
  r.read("ae_speed", s.ae_speed, "auto: share of the log brightness error corrected per frame", 0.01, 1);
  r.read("ae_min_exposure_s", s.ae_min_exposure_s, "auto: shortest exposure time", 1e-7, 10);
  r.read("ae_max_exposure_s", s.ae_max_exposure_s, "auto: longest exposure time", 1e-7, 10);
  r.read("ae_max_gain_db", s.ae_max_gain_db, "auto: highest analog gain", 0, 48);
  r.read("ae_meter_first_frame", s.ae_meter_first_frame, "auto: frame 0 starts converged (metered on its own radiance)");
  const std::string why = s.check();
  if (!why.empty()) r.fail(why.substr(0, why.find(' ')), why);
}

void read_render(ConfigReader& r, RenderOptions& o) {
  r.read("spp", o.spp, "samples per pixel, stratified (1 = exactly the pixel-centre ray)", 1, 256);
  r.read("motion_blur", o.motion_blur, "sample the trajectory across each frame's exposure interval");
  r.read("motion_steps", o.motion_steps, "poses per exposure interval when blurring", 2, 64);
  r.read("threads", o.threads, "render threads (0 = all cores); images do not depend on it", 0, 1024);
  r.read("shadow_bias_m", o.shadow_bias_m, "shadow-ray start offset along the normal", 0, 0.1);
  r.read("embree_isa", o.embree_isa,
         "Embree traversal kernels (its isa= device config; auto = the CPU's best); env MCVO_EMBREE_ISA wins",
         embree_isa_names());
  r.read("shading_isa", o.shading_isa,
         "our shading dispatch (auto = the CPU's best; every choice gives the same bytes); env MCVO_SHADING_ISA wins",
         shading_isa_names());
}

void read_lights(ConfigReader& r, LightsOptions& l) {
  ConfigReader sun = r.child("sun", "lighting: day");
  SunOptions& s = l.sun;
  sun.read("elevation_deg", s.elevation_deg, "sun elevation above the horizon", 1, 90);
  sun.read("azimuth_deg", s.azimuth_deg, "sun azimuth from world +x towards +y", -360, 360);
  sun.read("irradiance_w_m2", s.irradiance_w_m2, "visible-band sun irradiance at normal incidence (W/m^2)", 0, 1e5);
  sun.read("sky_zenith_w_m2_sr", s.sky_zenith_w_m2_sr, "sky radiance overhead", 0, 1e5);
  sun.read("sky_horizon_w_m2_sr", s.sky_horizon_w_m2_sr, "sky radiance at the horizon", 0, 1e5);
  sun.read("ground_albedo", s.ground_albedo, "albedo of the ground for light bounced up to downward faces", 0, 1);
  sun.read("ao_min", s.ao_min, "sky visibility at street level (street-canyon occlusion approximation)", 0, 1);
  sun.read("ao_height_m", s.ao_height_m, "height at which sky visibility is half-way from ao_min to 1", 0.01, 1000);
  sun.read("shadows", s.shadows, "trace sun shadow rays");
  sun.finish();
  ConfigReader nir = r.child("nir", "lighting: nir (illuminators on the rig)");
  NirOptions& n = l.nir;
  nir.read("count", n.count, "illuminators, evenly spread in yaw", 0, 32);
  nir.read("yaw_offset_deg", n.yaw_offset_deg, "yaw of the first illuminator (0 = forward)", -360, 360);
  nir.read("radius_m", n.radius_m, "distance of each illuminator from the rig axis", 0, 5);
  nir.read("height_m", n.height_m, "height above the ground", 0, 10);
  nir.read("pitch_deg", n.pitch_deg, "downward tilt", -90, 90);
  nir.read("cone_deg", n.cone_deg, "half angle of full intensity", 1, 89);
  nir.read("edge_deg", n.edge_deg, "smooth fall-off width outside the cone", 0, 89);
  nir.read("intensity_w_sr", n.intensity_w_sr, "radiant intensity on the axis at 850 nm (W/sr)", 0, 1e6);
  nir.read("shadows", n.shadows, "trace shadow rays to the illuminators");
  nir.finish();
  ConfigReader st = r.child("street", "lighting: unlit (street lamps, moonlight)");
  StreetLightOptions& t = l.street;
  st.read("intensity_w_sr", t.intensity_w_sr, "city street lamp radiant intensity, visible band, on the (downward) axis (W/sr)", 0, 1e6);
  st.read("cone_deg", t.cone_deg, "street lamp half angle of full intensity", 1, 180);
  st.read("edge_deg", t.edge_deg, "street lamp smooth edge width", 0, 90);
  st.read("cutoff_w_m2", t.cutoff_w_m2, "lamp reach: distance where its irradiance falls to this (smooth window over the last 20 %)", 1e-9, 1e3);
  st.read("moon_irradiance_w_m2", t.moon_irradiance_w_m2, "moonlight irradiance (hemisphere term, no shadows)", 0, 100);
  st.read("night_sky_w_m2_sr", t.night_sky_w_m2_sr, "night sky radiance (visible band)", 0, 100);
  st.read("shadows", t.shadows, "trace shadow rays to the lamps");
  st.finish();
}

}  // namespace

std::string SensorOptions::check() const {
  std::ostringstream e;
  if (ae_min_exposure_s > ae_max_exposure_s) e << "ae_min_exposure_s must be <= ae_max_exposure_s";
  else if (black_level_dn >= (1 << adc_bits) / 2) e << "black_level_dn must be below half the ADC range";
  return e.str();
}

std::string RenderOptions::check() const {
  std::ostringstream e;
  if (spp < 1) e << "spp must be >= 1";
  else if (motion_steps < 2) e << "motion_steps must be >= 2";
  else if (threads < 0) e << "threads must be >= 0";
  return e.str();
}

std::string LightsOptions::check() const { return ""; }

RenderSettings read_render_settings(const YAML::Node& sections, const std::string& file, const std::string& base_dir,
                                    std::vector<KeyDoc>* docs) {
  RenderSettings s;
  ConfigReader root(sections, file, "", nullptr);
  s.scene = scenes::read_scene_options(root.raw("scene"), file, base_dir, docs);
  {
    ConfigReader r(root.raw("sensor"), file, "sensor", docs);
    read_sensor(r, s.sensor);
    r.finish();
  }
  {
    ConfigReader r(root.raw("render"), file, "render", docs);
    read_render(r, s.render);
    r.finish();
  }
  {
    ConfigReader r(root.raw("lights"), file, "lights", docs);
    read_lights(r, s.lights);
    r.finish();
  }
  root.finish();
  return s;
}

std::vector<KeyDoc> render_key_docs() {
  std::vector<KeyDoc> docs;
  read_render_settings(YAML::Node(YAML::NodeType::Map), "<defaults>", "", &docs);
  return docs;
}

}  // namespace mcvo::renderer
