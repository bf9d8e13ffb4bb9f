#pragma once
// Static stereo for any rig: a keyframe camera's new points get their depth from each of its
// stereo partners in turn (core/rig_overlap.hpp: the declared partner, or the cameras whose view
// overlaps), each partner sweeping only the points the earlier ones left without depth.
#include <vector>

#include "core/rig_overlap.hpp"
#include "vo/options.hpp"
#include "vo/pyramid.hpp"

namespace mcvo::vo {

// Inverse distance per pixel of camera `cam` (0 where no partner found one).
std::vector<double> rig_stereo_depths(const FramePyramids& frame, const Rig& rig, int cam,
                                      const std::vector<StereoPartner>& partners, const std::vector<Vec2>& pixels,
                                      const DepthOptions& options);

}  // namespace mcvo::vo
