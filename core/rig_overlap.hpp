#pragma once
// Which cameras of a rig see the same space, from intrinsics and extrinsics alone: the static
// stereo pairs of a rig that declares none (a ring of cameras, a fisheye surround rig), chosen
// before any image is seen.
#include <string>
#include <vector>

#include "core/rig.hpp"

namespace mcvo {

struct OverlapOptions {
  int grid = 24;                 // bearings sampled on a grid x grid lattice over the image
  double min_distance_m = 2.0;   // the working range of the samples along each bearing
  double max_distance_m = 50.0;
  int distance_samples = 6;      // distances per bearing, uniform in inverse distance
  double margin_px = 4.0;        // a sample must land this far inside the other image
  std::string check() const;     // empty if usable, else the field and bound
};

// Share of (bearing, distance) samples of camera `from` that project into camera `to`'s image:
// 0 for cameras that never see the same point, near 1 for a narrow-baseline pair looking the
// same way.
double view_overlap(const RigCamera& from, const RigCamera& to, const OverlapOptions& options = {});

struct StereoPartner {
  int camera = -1;
  double overlap = 0.0;  // view_overlap(host, partner)
};

// The cameras each camera can run static stereo with, best first: its declared stereo_partner
// alone when it has one (the pair it was calibrated as), else every other camera whose overlap
// reaches min_overlap, by decreasing overlap (ties: lower index first).
std::vector<std::vector<StereoPartner>> stereo_partners(const Rig& rig, double min_overlap,
                                                        const OverlapOptions& options = {});

}  // namespace mcvo
