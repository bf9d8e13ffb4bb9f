#include "vo/rig_stereo.hpp"

#include "vo/depth_init.hpp"

namespace mcvo::vo {

std::vector<double> rig_stereo_depths(const FramePyramids& frame, const Rig& rig, int cam,
                                      const std::vector<StereoPartner>& partners, const std::vector<Vec2>& pixels,
                                      const DepthOptions& options) {
  std::vector<double> rho(pixels.size(), 0.0);
  std::vector<size_t> open(pixels.size());  // indices still without depth
  for (size_t i = 0; i < open.size(); ++i) open[i] = i;
  for (const StereoPartner& p : partners) {
    if (open.empty()) break;
    std::vector<Vec2> px;
    px.reserve(open.size());
    for (size_t i : open) px.push_back(pixels[i]);
    const SE3 T_partner_host = rig.cameras[p.camera].T_body_cam.inverse() * rig.cameras[cam].T_body_cam;
    const std::vector<double> found = stereo_depths(frame.cams[cam], rig.cameras[cam].camera, frame.cams[p.camera],
                                                    rig.cameras[p.camera].camera, T_partner_host, px, options);
    std::vector<size_t> still_open;
    for (size_t k = 0; k < open.size(); ++k) {
      if (found[k] > 0)
        rho[open[k]] = found[k];
      else
        still_open.push_back(open[k]);
    }
    open = std::move(still_open);
  }
  return rho;
}

}  // namespace mcvo::vo
