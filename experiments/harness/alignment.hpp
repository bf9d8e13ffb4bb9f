#pragma once
// Aligns an estimate to ground truth: none, SE(3) or Sim(3) Umeyama (least squares on
// positions), or the first pose. Optionally only the first N pairs determine the transform.
#include <string>
#include <vector>

#include "core/se3.hpp"

namespace mcvo::harness {

enum class AlignMethod { kNone, kSe3, kSim3, kFirst };
std::string to_string(AlignMethod m);
AlignMethod parse_align_method(const std::string& s, const std::string& what = "--align");

// What fixes the rotation about the travel axis when the matched positions are nearly collinear
// (positions alone leave it free: SE(3) Umeyama then lands on an arbitrary, often flipped, roll).
enum class DegenerateRoll {
  kOrientation,  // the roll that best aligns the orientations (least squares over all pairs)
  kFirstPose,    // the roll that aligns the first pair's orientations
  kPositions,    // keep Umeyama's roll (evo's behaviour); the rotation error is then not reported
};
std::string to_string(DegenerateRoll r);
DegenerateRoll parse_degenerate_roll(const std::string& s, const std::string& what = "--degenerate-roll");

struct AlignmentOptions {
  AlignMethod method = AlignMethod::kSe3;
  int first_n = 0;  // 0: use all pairs
  // Near rank one: the second singular value of the centred positions (ground truth or estimate)
  // below this fraction of the first. 0.05: the VO's position errors are about 1 % of the
  // distance L, i.e. about 3.5 % of the along-track singular value per pose (sigma_1 ~ L/sqrt(12)
  // for steady motion), so below 5 % the lateral spread is no larger than the error and the roll
  // fitted to positions is decided by the error (docs/harness.md, "Alignment").
  double rank_one_sv_ratio = 0.05;
  DegenerateRoll degenerate_roll = DegenerateRoll::kOrientation;
  std::string check() const;
};

struct Alignment {
  AlignMethod method = AlignMethod::kNone;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;
  int pairs_used = 0;
  bool reflection_corrected = false;  // the SVD gave det(U V^T) < 0 and was corrected
  bool near_rank_one = false;         // positions nearly collinear (sv_ratio < rank_one_sv_ratio)
  double eigen_ratio = 0.0;           // lambda2 / lambda1 of the estimate positions' covariance
  double sv_ratio = 0.0;              // sigma2 / sigma1 of the centred positions (smaller of gt, estimate)
  // How the rotation about the travel axis was fixed: "positions" (Umeyama, not degenerate),
  // "orientation" or "first-pose" (degenerate, taken from the orientations), "undetermined"
  // (degenerate and kPositions asked for: the rotation error must not be reported).
  std::string roll_source = "positions";
  bool rotation_determined() const { return roll_source != "undetermined"; }
  // p' = scale * R * p + t; orientation R * R_est.
  SE3 apply(const SE3& T) const;
};

// Umeyama (1991): finds s, R, t minimising sum |dst - (s R src + t)|^2. Throws InputError on
// fewer than 3 points, non-finite input or (near-)zero spread of src.
// near_rank_one / sv_ratio describe src.
Alignment umeyama(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale,
                  double rank_one_sv_ratio = 0.05);

// sigma2 / sigma1 of the centred positions (0 for fewer than 2 points or no spread).
double singular_value_ratio(const std::vector<Vec3>& p);

// Transform mapping est onto gt (pairs given in matching order). For se3/sim3 on nearly collinear
// positions the rotation about the travel axis comes from o.degenerate_roll.
Alignment align(const std::vector<SE3>& T_world_gt, const std::vector<SE3>& T_world_est,
                const AlignmentOptions& o);

}  // namespace mcvo::harness
