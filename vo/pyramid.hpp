#pragma once
// Image pyramids with gradients, one per camera of a multi-frame.
#include <array>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "core/image.hpp"

namespace mcvo::vo {

// One camera's pyramid: level l is the image halved l times by 2x2 averaging (which matches
// Camera::scaled(l): u_l = (u + 0.5) / 2^l - 0.5), with central-difference gradients.
struct CameraPyramid {
  std::vector<cv::Mat> image;    // CV_32F intensities 0..255
  std::vector<cv::Mat> grad_x;   // CV_32F
  std::vector<cv::Mat> grad_y;   // CV_32F
  std::vector<Camera> camera;    // Camera::scaled(l)
  double exposure_s = 0.0;       // 0 when unknown
  std::shared_ptr<const std::vector<cv::Mat>> vignetting;  // V per level (CV_32F); null: V = 1
  const cv::Mat* vignetting_at(int level) const {
    return vignetting && level < static_cast<int>(vignetting->size()) ? &(*vignetting)[level] : nullptr;
  }
  int levels() const { return static_cast<int>(image.size()); }
};

// A level is only built while both sides stay >= 8 pixels. gradients = false leaves grad_x /
// grad_y empty (the tracker samples the image's own interpolant; only point selection on a new
// keyframe needs them: add_gradients then).
CameraPyramid build_pyramid(const Image8& image, const Camera& camera, int levels, double exposure_s = 0.0,
                            bool gradients = true);
CameraPyramid build_pyramid(const cv::Mat& image32f, const Camera& camera, int levels, double exposure_s = 0.0,
                            bool gradients = true);
// Fills grad_x / grad_y of every level if they are missing.
void add_gradients(CameraPyramid* pyramid);

// Central differences (one-sided at the border).
void image_gradients(const cv::Mat& image, cv::Mat* gx, cv::Mat* gy);
cv::Mat to_float_mat(const Image8& image);

struct FramePyramids {
  int64_t t_ns = 0;
  std::vector<CameraPyramid> cams;
};

// The rig's photometric calibration as the VO uses it (DSO's model, I = G(g V(x) L)): the
// inverse response G^-1 is applied to the images on the way into the pyramid (a lookup), while
// the vignetting V stays a per-level map that the residuals apply as V(u_target) / V(u_host).
// Dividing the images by V instead would amplify noise at the borders (x6.5 in the corners of a
// 90-degree pinhole), and every threshold in intensity units would mean something else there.
class PhotometricModel {
 public:
  PhotometricModel() = default;
  PhotometricModel(const Rig& rig, int levels);
  // The 8-bit image through G^-1 (0..255 stays 0..255), CV_32F.
  cv::Mat linearise(int cam, const Image8& image) const;
  // V per pixel at each level (CV_32F, 2x2 means like the images); null when V = 1.
  std::shared_ptr<const std::vector<cv::Mat>> vignetting(int cam) const {
    return cam < static_cast<int>(cams_.size()) ? cams_[cam].vignetting : nullptr;
  }

 private:
  struct Cam {
    bool linear = true;
    std::array<float, 256> inverse_response{};
    std::shared_ptr<const std::vector<cv::Mat>> vignetting;
  };
  std::vector<Cam> cams_;
};

// photometric: optional (nullptr: the raw 8-bit values, no vignetting maps).
FramePyramids build_frame_pyramids(const MultiFrame& frame, const Rig& rig, int levels,
                                   const PhotometricModel* photometric = nullptr, bool gradients = true);

}  // namespace mcvo::vo
