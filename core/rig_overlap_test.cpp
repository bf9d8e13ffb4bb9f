#include "core/rig_overlap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace mcvo {
namespace {

Rig preset(const std::string& name, const std::string& model = "pinhole", double hfov_deg = 90.0) {
  RigOptions o;
  o.preset = name;
  o.model = model;
  o.hfov_deg = hfov_deg;
  return make_rig(o);
}

TEST(ViewOverlap, SameCentreYawedCamerasMatchTheAnalyticShare) {
  // Two pinhole cameras with one centre, 90 degrees wide (normalised image u in [-1, 1], v in
  // [-a, a]), the second yawed by psi = 60 degrees towards +u. Far away (translation
  // irrelevant) the ray (u, v, 1) has depth z = u sin psi + cos psi in the second camera; it
  // lands inside iff u >= u0 = tan(psi - 45 deg) (the second image's edge) and |v| <= a z. So a
  // column u keeps the share min(1, z) of its rows, z reaching 1 at u1 = tan(psi / 2):
  //   share = 1/2 [ sin(psi)/2 (u1^2 - u0^2) + cos(psi) (u1 - u0) + (1 - u1) ] = 0.3452.
  RigOptions ro;
  ro.preset = "ring-6";
  ro.mount_radius_m = 0.0;
  const Rig rig = make_rig(ro);
  OverlapOptions o;
  o.grid = 200;
  o.min_distance_m = 1e4;
  o.max_distance_m = 2e4;
  o.margin_px = 0.0;
  const double psi = M_PI / 3, u0 = std::tan(psi - M_PI / 4), u1 = std::tan(psi / 2);
  const double expected =
      0.5 * (0.5 * std::sin(psi) * (u1 * u1 - u0 * u0) + std::cos(psi) * (u1 - u0) + (1 - u1));
  // The 200 x 200 lattice resolves the boundary to half a cell: 1/400 of the image per edge.
  EXPECT_NEAR(view_overlap(rig.cameras[0], rig.cameras[1], o), expected, 0.005);
  EXPECT_NEAR(view_overlap(rig.cameras[1], rig.cameras[0], o), expected, 0.005);  // symmetric here
}

TEST(ViewOverlap, RingNeighboursOverlapOppositeCamerasDoNot) {
  const Rig rig = preset("ring-6");
  const double neighbour = view_overlap(rig.cameras[0], rig.cameras[1]);
  std::cout << "[measure] ring-6 neighbour overlap " << neighbour << "\n";
  EXPECT_GT(neighbour, 0.2);
  EXPECT_LT(neighbour, 0.3452);  // below coincident centres' share: the 0.3 m baseline
  EXPECT_EQ(view_overlap(rig.cameras[0], rig.cameras[2]), 0.0);  // 120 degrees apart
  EXPECT_EQ(view_overlap(rig.cameras[0], rig.cameras[3]), 0.0);  // opposite
  const auto partners = stereo_partners(rig, 0.1);
  for (int i = 0; i < rig.size(); ++i) {
    ASSERT_EQ(partners[i].size(), 2u) << "camera " << i;
    // Both neighbours, equally good by symmetry; the lower index first on a tie.
    const int left = (i + 1) % 6, right = (i + 5) % 6;
    EXPECT_TRUE((partners[i][0].camera == left && partners[i][1].camera == right) ||
                (partners[i][0].camera == right && partners[i][1].camera == left));
    EXPECT_NEAR(partners[i][0].overlap, partners[i][1].overlap, 1e-9);
  }
}

TEST(ViewOverlap, NinetyDegreeRingHasNoPairWorthAStereoSweep) {
  // ring-4 of 90-degree cameras: neighbours' fields only touch (at infinity the share is 0;
  // near, the mount offsets let a sliver through).
  const Rig rig = preset("ring-4");
  const double share = view_overlap(rig.cameras[0], rig.cameras[1]);
  std::cout << "[measure] ring-4 neighbour overlap " << share << "\n";
  EXPECT_LT(share, 0.1);
  for (const auto& p : stereo_partners(rig, 0.1)) EXPECT_TRUE(p.empty());
}

TEST(ViewOverlap, WideFisheyeRingNeighboursOverlap) {
  const Rig rig = preset("ring-4", "kannala-brandt", 180.0);
  const double share = view_overlap(rig.cameras[0], rig.cameras[1]);
  std::cout << "[measure] ring-4 180-degree fisheye neighbour overlap " << share << "\n";
  EXPECT_GT(share, 0.2);
  EXPECT_EQ(stereo_partners(rig, 0.1)[0].size(), 2u);  // both neighbours, not the opposite camera
}

TEST(StereoPartners, DeclaredPairsStayTheOnlyPartners) {
  const Rig rig = preset("surround-2x2");
  const auto partners = stereo_partners(rig, 0.1);
  for (int i = 0; i < rig.size(); ++i) {
    ASSERT_EQ(partners[i].size(), 1u);
    EXPECT_EQ(partners[i][0].camera, rig.cameras[i].stereo_partner);
    EXPECT_GT(partners[i][0].overlap, 0.8);  // 0.5 m baseline, parallel axes
  }
}

TEST(ViewOverlap, BadOptionsNameTheField) {
  const Rig rig = preset("ring-6");
  OverlapOptions o;
  o.max_distance_m = 1.0;
  try {
    view_overlap(rig.cameras[0], rig.cameras[1], o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_distance_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace mcvo
