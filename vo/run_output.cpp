#include "vo/run_output.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mcvo::vo {

std::string frames_csv(const std::vector<FrameStatus>& st, int ncam) {
  std::ostringstream os;
  os << "timestamp_ns,quality,stage,num_observations,inliers,photometric_rmse";
  for (int c = 0; c < ncam; ++c) os << ",active_cam" << c;
  os << ",keyframe_id,is_keyframe,track_ms,frame_ms,segment,resets,hypotheses\n";
  char buf[64];
  for (const auto& s : st) {
    os << s.t_ns << ',' << to_string(s.quality) << ',' << to_string(s.stage) << ',';
    // The tracking indicators exist only for frames the tracker gave a pose; a lost frame or the
    // first frame of a segment (a keyframe made, nothing tracked) has none: `nan`, not 0.
    if (s.stage == Stage::kTracking && s.has_pose) {
      std::snprintf(buf, sizeof buf, "%.4f", s.photometric_rmse);
      os << s.num_observations << ',' << s.inliers << ',' << buf;
    } else {
      os << "nan,nan,nan";
    }
    for (int c = 0; c < ncam; ++c) os << ',' << (c < static_cast<int>(s.active_per_camera.size()) ? s.active_per_camera[c] : 0);
    os << ',' << s.keyframe_id << ',' << (s.is_keyframe ? 1 : 0) << ',';
    std::snprintf(buf, sizeof buf, "%.3f,%.3f", s.track_ms, s.frame_ms);
    os << buf << ',' << s.segment << ',' << s.resets << ',' << s.hypotheses_tried << '\n';
  }
  return os.str();
}

Trajectory camera_trajectory_every_frame(const std::vector<FrameStatus>& st, const SE3& T_body_cam) {
  Trajectory out;
  out.reserve(st.size());
  const auto first = std::find_if(st.begin(), st.end(), [](const FrameStatus& s) { return s.has_pose; });
  const SE3 T_c0_world = first == st.end() ? SE3() : (first->T_world_body * T_body_cam).inverse();
  SE3 last;  // identity until the first pose
  for (const auto& s : st) {
    if (s.has_pose) last = T_c0_world * s.T_world_body * T_body_cam;
    out.push_back({s.t_ns, last});
  }
  return out;
}

std::vector<std::vector<unsigned char>> overlay_pngs(const VoSystem& vo, const MultiFrame& frame) {
  std::vector<std::vector<unsigned char>> out;
  const Keyframe* kf = vo.reference();
  const auto& outl = vo.last_outliers();
  const auto& uv = vo.last_projections();
  for (size_t c = 0; c < frame.cameras.size(); ++c) {
    const Image8& im = frame.cameras[c].image;
    cv::Mat g(im.height, im.width, CV_8U, const_cast<uint8_t*>(im.data.data()));
    cv::Mat bgr;
    cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
    if (kf && c < kf->points.size()) {
      for (size_t i = 0; i < kf->points[c].size(); ++i) {
        const MapPoint& p = kf->points[c][i];
        if (!p.active) continue;
        Vec2 at = p.u;
        if (c < uv.size()) {
          if (i >= uv[c].size() || !std::isfinite(uv[c][i].x())) continue;  // not seen in this frame
          at = uv[c][i];
        }
        const cv::Point q(static_cast<int>(std::lround(at.x())), static_cast<int>(std::lround(at.y())));
        const bool is_out = c < outl.size() && i < outl[c].size() && outl[c][i];
        if (is_out) {
          cv::drawMarker(bgr, q, cv::Scalar(255, 255, 255), cv::MARKER_TILTED_CROSS, 5, 1);
          continue;
        }
        // rho 0 (far) .. 0.5 (2 m, near): blue .. red.
        const double s = std::clamp(p.rho / 0.5, 0.0, 1.0);
        cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(120 * (1 - s)), 255, 255)), col;
        cv::cvtColor(hsv, col, cv::COLOR_HSV2BGR);
        const cv::Vec3b v = col.at<cv::Vec3b>(0, 0);
        cv::circle(bgr, q, 2, cv::Scalar(v[0], v[1], v[2]), -1);
      }
    }
    std::vector<unsigned char> png;
    cv::imencode(".png", bgr, png);
    out.push_back(std::move(png));
  }
  return out;
}

double peak_rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // kilobytes on Linux
}

}  // namespace mcvo::vo
