#include "vo/pyramid.hpp"

#include <cmath>
#include <stdexcept>

#include "core/rig.hpp"
#include "vo/photometric.hpp"

namespace mcvo::vo {

cv::Mat to_float_mat(const Image8& image) {
  cv::Mat m(image.height, image.width, CV_32F);
  for (int y = 0; y < image.height; ++y) {
    float* row = m.ptr<float>(y);
    const uint8_t* src = image.data.data() + static_cast<size_t>(y) * image.width;
    for (int x = 0; x < image.width; ++x) row[x] = static_cast<float>(src[x]);
  }
  return m;
}

void image_gradients(const cv::Mat& im, cv::Mat* gx, cv::Mat* gy) {
  const int w = im.cols, h = im.rows;
  gx->create(h, w, CV_32F);
  gy->create(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const float* r = im.ptr<float>(y);
    const float* up = im.ptr<float>(y > 0 ? y - 1 : y);
    const float* dn = im.ptr<float>(y + 1 < h ? y + 1 : y);
    const float sy = (y > 0 && y + 1 < h) ? 0.5f : 1.f;
    float* ox = gx->ptr<float>(y);
    float* oy = gy->ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const int xl = x > 0 ? x - 1 : x, xr = x + 1 < w ? x + 1 : x;
      ox[x] = (r[xr] - r[xl]) * ((x > 0 && x + 1 < w) ? 0.5f : 1.f);
      oy[x] = (dn[x] - up[x]) * sy;
    }
  }
}

CameraPyramid build_pyramid(const cv::Mat& image32f, const Camera& camera, int levels, double exposure_s,
                            bool gradients) {
  if (image32f.type() != CV_32F) throw std::invalid_argument("build_pyramid: expected CV_32F");
  CameraPyramid p;
  p.exposure_s = exposure_s;
  cv::Mat cur = image32f;
  for (int l = 0; l < levels; ++l) {
    if (l > 0) {
      if (cur.cols / 2 < 8 || cur.rows / 2 < 8) break;
      cur = half_resolution(cur);
    }
    p.image.push_back(cur);
    p.camera.push_back(camera.scaled(l));
  }
  if (gradients) add_gradients(&p);
  return p;
}

void add_gradients(CameraPyramid* p) {
  if (p->grad_x.size() == p->image.size() && p->grad_y.size() == p->image.size()) return;
  p->grad_x.assign(p->image.size(), cv::Mat());
  p->grad_y.assign(p->image.size(), cv::Mat());
  for (size_t l = 0; l < p->image.size(); ++l) image_gradients(p->image[l], &p->grad_x[l], &p->grad_y[l]);
}

CameraPyramid build_pyramid(const Image8& image, const Camera& camera, int levels, double exposure_s,
                            bool gradients) {
  return build_pyramid(to_float_mat(image), camera, levels, exposure_s, gradients);
}

PhotometricModel::PhotometricModel(const Rig& rig, int levels) {
  for (const RigCamera& rc : rig.cameras) {
    Cam c;
    c.linear = rc.photometric.gamma == 1.0;
    for (int v = 0; v < 256; ++v)
      c.inverse_response[v] = static_cast<float>(255.0 * std::pow(v / 255.0, rc.photometric.gamma));
    if (rc.photometric.vignetting > 0) {
      const int w = rc.camera.width(), h = rc.camera.height();
      cv::Mat v0(h, w, CV_32F, cv::Scalar(1.0f));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          Vec3 b;
          if (rc.camera.unproject(Vec2(x, y), &b))
            v0.at<float>(y, x) = static_cast<float>(vignetting_factor(rc.photometric.vignetting, b));
        }
      // The same levels as the image pyramid (build_pyramid's halving), without the gradients.
      auto maps = std::make_shared<std::vector<cv::Mat>>(build_pyramid(v0, rc.camera, levels).image);
      c.vignetting = std::move(maps);
    }
    cams_.push_back(std::move(c));
  }
}

cv::Mat PhotometricModel::linearise(int cam, const Image8& image) const {
  if (cam >= static_cast<int>(cams_.size()) || cams_[cam].linear) return to_float_mat(image);
  const Cam& c = cams_[cam];
  cv::Mat m(image.height, image.width, CV_32F);
  for (int y = 0; y < image.height; ++y) {
    float* row = m.ptr<float>(y);
    const uint8_t* src = image.data.data() + static_cast<size_t>(y) * image.width;
    for (int x = 0; x < image.width; ++x) row[x] = c.inverse_response[src[x]];
  }
  return m;
}

FramePyramids build_frame_pyramids(const MultiFrame& frame, const Rig& rig, int levels,
                                   const PhotometricModel* photometric, bool gradients) {
  if (static_cast<int>(frame.cameras.size()) != rig.size())
    throw std::invalid_argument("multi-frame has " + std::to_string(frame.cameras.size()) +
                                " images for a rig of " + std::to_string(rig.size()));
  FramePyramids f;
  f.t_ns = frame.t_ns;
  for (int i = 0; i < rig.size(); ++i) {
    const auto& ci = frame.cameras[i];
    const Camera& cam = rig.cameras[i].camera;
    if (ci.image.width != cam.width() || ci.image.height != cam.height())
      throw std::invalid_argument("image of camera " + std::to_string(i) + " is " +
                                  std::to_string(ci.image.width) + "x" + std::to_string(ci.image.height) +
                                  ", the rig says " + std::to_string(cam.width()) + "x" +
                                  std::to_string(cam.height()));
    if (photometric) {
      f.cams.push_back(build_pyramid(photometric->linearise(i, ci.image), cam, levels, ci.exposure_s, gradients));
      f.cams.back().vignetting = photometric->vignetting(i);
    } else {
      f.cams.push_back(build_pyramid(ci.image, cam, levels, ci.exposure_s, gradients));
    }
  }
  return f;
}

}  // namespace mcvo::vo
