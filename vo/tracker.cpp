#include "vo/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "vo/photometric.hpp"

namespace mcvo::vo {
namespace {

// Points per chunk: enough to keep a chunk's fixed cost (pose products, setup) small, few enough
// that the 2-5 levels' chunks spread evenly over the threads.
constexpr int kChunkPoints = 256;

double huber_energy(double r, double k) {
  const double a = std::abs(r);
  return a <= k ? r * r : 2.0 * k * a - k * k;
}

double exposure_ratio(double t_target, double t_host, bool use) {
  return (use && t_target > 0 && t_host > 0) ? t_target / t_host : 1.0;
}

}  // namespace

bool evaluate_point(const RefPoint& p, const SE3& T_cam_body_target, const SE3& T_target_host,
                    const SE3& T_body_cam_host, const Camera& cam, const cv::Mat& image,
                    const TargetPhotometry& ph, const Vec2& affine, PointResidual* out, bool jacobians) {
  const cv::Mat* vignetting = ph.vignetting;
  const bool active_illumination = ph.active_illumination;
  const std::vector<CameraLamp>* lamps = ph.lamps;
  const Vec3 Pb = T_body_cam_host.rotation() * p.bearing + T_body_cam_host.translation() * p.rho;
  const Mat3 R_th = T_target_host.rotation();
  const Vec3 Y = R_th * Pb + T_target_host.translation() * p.rho;
  const Mat3 R_cb = T_cam_body_target.rotation();
  const Vec3 X = R_cb * Y + T_cam_body_target.translation() * p.rho;
  Vec2 uv;
  Mat23 d_uv_d_X;
  if (!cam.project(X, &uv, jacobians ? &d_uv_d_X : nullptr)) return false;
  if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) return false;
  out->u_target = uv;
  // Brightness factor of the rig's own light, s, and (for the Jacobian) its gradient by X and by
  // the normal in the target camera.
  double s = 1.0;
  Eigen::RowVector3d d_s_d_X = Eigen::RowVector3d::Zero(), d_s_d_n = Eigen::RowVector3d::Zero();
  const bool lamp_model = active_illumination && lamps && !lamps->empty();
  Vec3 n_body = Vec3::Zero();  // the normal in the target body frame
  if (lamp_model) {
    if (!(p.host_irradiance > 0)) return false;
    n_body = R_th * (T_body_cam_host.rotation() * p.normal);
    const Vec3 n_t = R_cb * n_body;
    Eigen::RowVector3d d_E_d_P, d_E_d_n;
    const double E = lamp_irradiance(*lamps, X / p.rho, n_t, jacobians ? &d_E_d_P : nullptr,
                                     jacobians ? &d_E_d_n : nullptr);
    s = E / p.host_irradiance;
    if (jacobians) {
      d_s_d_X = d_E_d_P / (p.rho * p.host_irradiance);
      d_s_d_n = d_E_d_n / p.host_irradiance;
    }
  } else if (active_illumination) {
    const double n2 = X.squaredNorm();
    s = 1.0 / n2;
    d_s_d_X = -2.0 * X.transpose() / (n2 * n2);
  }
  PatternVignetting vt;
  if (!sample_vignetting(vignetting, uv.x(), uv.y(), &vt)) return false;
  const double gain = ph.exposure_ratio * std::exp(affine.x());
  Eigen::Matrix<double, 3, 6> d_X_d_pose;
  Eigen::Matrix<double, 2, 6> d_uv_d_pose;
  Eigen::Matrix<double, 1, 6> d_s_d_pose;
  if (jacobians) {
    d_X_d_pose.leftCols<3>() = R_cb * p.rho;
    d_X_d_pose.rightCols<3>() = -R_cb * hat(Y);
    d_uv_d_pose = d_uv_d_X * d_X_d_pose;
    d_s_d_pose = d_s_d_X * d_X_d_pose;
    // The normal turns with the rotation only: n_t = R_cb exp(w) R_th R_bc n_h.
    if (lamp_model) d_s_d_pose.rightCols<3>() -= d_s_d_n * R_cb * hat(n_body);
  }
  for (int k = 0; k < kPatternSize; ++k) {
    float v, gx, gy;
    if (!sample_bilinear(image, uv.x() + kPattern[k][0], uv.y() + kPattern[k][1], &v, &gx, &gy)) return false;
    const double host = p.host[k] * vt.v[k];  // the host radiance as the target's pixel sees it
    const double predicted = gain * s * host + affine.y();
    // Beyond the white level the sensor clips: the prediction does too, and no longer depends on
    // the parameters (only the image term of the Jacobian remains).
    const bool clipped = predicted > ph.white_level;
    out->r[k] = v - (clipped ? ph.white_level : predicted);
    out->grad_sq[k] = static_cast<double>(gx) * gx + static_cast<double>(gy) * gy;
    if (jacobians) {
      out->d_r_d_pose.row(k) = gx * d_uv_d_pose.row(0) + gy * d_uv_d_pose.row(1);
      if (clipped) {
        out->d_r_d_affine.row(k).setZero();
        continue;
      }
      if (active_illumination) out->d_r_d_pose.row(k) -= gain * host * d_s_d_pose;
      if (vignetting)
        out->d_r_d_pose.row(k) -=
            (gain * s * p.host[k]) * (vt.d_v_du[k] * d_uv_d_pose.row(0) + vt.d_v_dv[k] * d_uv_d_pose.row(1));
      out->d_r_d_affine(k, 0) = -gain * s * host;
      out->d_r_d_affine(k, 1) = -1.0;
    }
  }
  return true;
}

struct Tracker::Threads {
  explicit Threads(int n) : arena(n) {}
  tbb::task_arena arena;
};

Tracker::~Tracker() = default;

Tracker::Tracker(const Rig& rig, const PhotometricOptions& photometric, const TrackerOptions& options)
    : rig_(rig), photo_(photometric), opt_(options) {
  if (options.num_threads > 1) threads_ = std::make_unique<Threads>(options.num_threads);
  for (const auto& c : rig_.cameras) {
    T_cam_body_.push_back(c.T_body_cam.inverse());
    lamps_.push_back(photo_.active_illumination ? lamps_in_camera(rig_.illuminators, T_cam_body_.back())
                                                : std::vector<CameraLamp>{});
  }
}

TargetPhotometry Tracker::photometry(int cam, const CameraPyramid& target, int level) const {
  TargetPhotometry ph;
  ph.vignetting = target.vignetting_at(level);
  ph.exposure_ratio = exposure_ratio(target.exposure_s, host_exposure_[cam], photo_.use_exposure);
  ph.active_illumination = photo_.active_illumination;
  ph.lamps = &lamps_[cam];
  ph.white_level = photo_.white_level;
  return ph;
}

int Tracker::reference_points() const {
  if (levels_.empty()) return 0;
  int n = 0;
  for (const auto& c : levels_[0]) n += static_cast<int>(c.size());
  return n;
}

void Tracker::set_reference(const Keyframe& kf) {
  const int ncam = rig_.size();
  int nlev = kf.pyramids.cams.empty() ? 0 : kf.pyramids.cams[0].levels();
  for (const auto& c : kf.pyramids.cams) nlev = std::min(nlev, c.levels());
  levels_.assign(nlev, std::vector<std::vector<RefPoint>>(ncam));
  host_exposure_.assign(ncam, 0.0);
  for (int c = 0; c < ncam; ++c) {
    const CameraPyramid& pyr = kf.pyramids.cams[c];
    host_exposure_[c] = pyr.exposure_s;
    const double b_host = c < static_cast<int>(kf.affine.size()) ? kf.affine[c].b : 0.0;
    // The lamps' irradiance at each point (lamp model only): the same at every level.
    std::vector<double> irradiance(kf.points[c].size(), 0.0);
    if (!lamps_[c].empty())
      for (size_t i = 0; i < kf.points[c].size(); ++i) {
        const MapPoint& mp = kf.points[c][i];
        if (mp.active && mp.rho > 0) irradiance[i] = lamp_irradiance(lamps_[c], mp.bearing / mp.rho, mp.normal);
      }
    for (int l = 0; l < nlev; ++l) {
      const double scale = 1.0 / static_cast<double>(1 << l);
      const cv::Mat& im = pyr.image[l];
      // At coarse levels keep one point per level pixel: finer detail is averaged away anyway.
      std::vector<uint8_t> taken(l >= 2 ? static_cast<size_t>(im.cols) * im.rows : 0, 0);
      for (size_t i = 0; i < kf.points[c].size(); ++i) {
        const MapPoint& mp = kf.points[c][i];
        if (!mp.active || !(mp.rho > 0)) continue;
        RefPoint rp;
        rp.bearing = mp.bearing;
        rp.rho = mp.rho;
        rp.normal = mp.normal;
        if (!lamps_[c].empty()) {
          // Points the lamps do not reach carry no brightness to predict.
          rp.host_irradiance = irradiance[i];
          if (!(rp.host_irradiance > 0)) continue;
        }
        rp.u = (mp.u.array() + 0.5) * scale - 0.5;
        rp.index = static_cast<int>(i);
        if (l >= 2) {
          const int x = static_cast<int>(std::lround(rp.u.x())), y = static_cast<int>(std::lround(rp.u.y()));
          if (x < 0 || y < 0 || x >= im.cols || y >= im.rows) continue;
          uint8_t& t = taken[static_cast<size_t>(y) * im.cols + x];
          if (t) continue;
          t = 1;
        }
        PatternVignetting vh;
        bool ok = sample_vignetting(pyr.vignetting_at(l), rp.u.x(), rp.u.y(), &vh);
        for (int k = 0; k < kPatternSize && ok; ++k) {
          float v;
          ok = sample_bilinear(im, rp.u.x() + kPattern[k][0], rp.u.y() + kPattern[k][1], &v);
          rp.host[k] = static_cast<float>((v - b_host) / vh.v[k]);
        }
        if (ok) levels_[l][c].push_back(rp);
      }
      // Coarser levels need fewer points (blurred, fewer pixels): keep about n0 / 2^l, at least
      // 300 per camera, evenly over the list (which runs over the image), so that the whole
      // coarse-to-fine pass costs about twice the finest level.
      if (l > 0) {
        auto& v = levels_[l][c];
        const size_t n0 = levels_[0][c].size();
        const size_t keep = std::max<size_t>(300, n0 >> l);
        if (v.size() > keep) {
          std::vector<RefPoint> sub;
          sub.reserve(keep);
          for (size_t i = 0; i < keep; ++i) sub.push_back(v[i * v.size() / keep]);
          v.swap(sub);
        }
      }
    }
  }
  // Row-major order of the host pixels: the target reads then sweep the image rows in order (the
  // motion between frames is small), which the caches and prefetchers reward.
  for (int l = 0; l < nlev; ++l)
    for (int c = 0; c < ncam; ++c)
      std::stable_sort(levels_[l][c].begin(), levels_[l][c].end(), [](const RefPoint& a, const RefPoint& b) {
        const long ra = std::lround(a.u.y()), rb = std::lround(b.u.y());
        return ra != rb ? ra < rb : a.u.x() < b.u.x();
      });
  // Pack for the fast path.
  packed_.assign(nlev, std::vector<Packed>(ncam));
  for (int l = 0; l < nlev; ++l)
    for (int c = 0; c < ncam; ++c) {
      const SE3& T_bc = rig_.cameras[c].T_body_cam;
      const Mat3 R_bc = T_bc.rotation();
      Packed& pk = packed_[l][c];
      const auto& pts = levels_[l][c];
      pk.geo.resize(4 * pts.size());
      pk.host.resize(8 * pts.size());
      pk.u.resize(2 * pts.size());
      pk.index.resize(pts.size());
      if (!lamps_[c].empty()) pk.lamp.resize(4 * pts.size());
      for (size_t i = 0; i < pts.size(); ++i) {
        const RefPoint& p = pts[i];
        const Vec3 P = R_bc * p.bearing + T_bc.translation() * p.rho;
        for (int d = 0; d < 3; ++d) pk.geo[4 * i + d] = P[d];
        pk.geo[4 * i + 3] = p.rho;
        for (int k = 0; k < kPatternSize; ++k) pk.host[8 * i + k] = p.host[k];
        pk.u[2 * i] = static_cast<float>(p.u.x());
        pk.u[2 * i + 1] = static_cast<float>(p.u.y());
        pk.index[i] = p.index;
        if (!pk.lamp.empty()) {
          const Vec3 n = R_bc * p.normal;
          for (int d = 0; d < 3; ++d) pk.lamp[4 * i + d] = n[d];
          pk.lamp[4 * i + 3] = p.host_irradiance;
        }
      }
    }
  // Fixed chunks per level: cameras in order, each camera's points cut every kChunkPoints.
  chunks_.assign(nlev, {});
  for (int l = 0; l < nlev; ++l)
    for (int c = 0; c < ncam; ++c) {
      const int n = static_cast<int>(levels_[l][c].size());
      for (int b = 0; b < n; b += kChunkPoints) chunks_[l].push_back({c, b, std::min(n, b + kChunkPoints)});
    }
  if (static_cast<int>(evaluations_.size()) < nlev) evaluations_.resize(nlev, 0);
  // Scales of the convergence test: the largest focal length per level, the mean inverse distance.
  focal_.assign(nlev, 0.0);
  for (int l = 0; l < nlev; ++l)
    for (int c = 0; c < ncam; ++c) {
      const Vec4 k = kf.pyramids.cams[c].camera[l].intrinsics();
      focal_[l] = std::max(focal_[l], std::max(k[0], k[1]));
    }
  double rs = 0;
  int rn = 0;
  for (int c = 0; c < ncam && nlev > 0; ++c)
    for (const RefPoint& p : levels_[0][c]) {
      rs += p.rho;
      ++rn;
    }
  rho_mean_ = rn > 0 ? rs / rn : 0.0;
}

void Tracker::ChunkSums::clear() {
  H.setZero();
  b.setZero();
  energy = flow = flow_rf = 0;
  points = inlier_points = 0;
}


// The fast path. Per point, in double: the projection and its derivatives by the pose (2x6), and
// the light factor s with its derivative (active illumination). Per pattern pixel, in float: one
// set of bilinear weights (the pattern offsets are whole pixels, so every pattern pixel, and the
// vignetting map at the same coordinates, shares the fractional part), the residual, and the
// Jacobian written as
//   d r_k / d pose = A_k du + B_k dv + C_k ds,   d r_k / d(a, b) = (E_k, F_k)
// with du, dv the rows of d uv / d pose and ds = d s / d pose (the same for all eight pixels).
// The point's eight residuals then enter H as D^T M D with the 5x5 moment M = sum w z z^T,
// z = (A, B, C, E, F): one 5x5 accumulation per pixel instead of an 8x8 one.
void Tracker::evaluate_packed(int level, int c, int begin, int end, const FramePyramids& target, const TrackState& s,
                              double cutoff, bool build, bool flow, ChunkSums* sums, std::vector<bool>* outlier,
                              std::vector<Vec2>* uv_out) const {
  const CameraPyramid& tp = target.cams[c];
  if (level >= tp.levels()) return;
  const Camera& cam = tp.camera[level];
  // The pinhole's projection inlined (the variant's dispatch costs more than the projection).
  const Pinhole* pinhole = std::get_if<Pinhole>(&cam.model());
  auto project = [&](const Vec3& X, Vec2* uv, Mat23* d_uv_d_X) {
    return pinhole ? pinhole->project(X, uv, d_uv_d_X) : cam.project(X, uv, d_uv_d_X);
  };
  const cv::Mat& im = tp.image[level];
  const TargetPhotometry ph = photometry(c, tp, level);
  const cv::Mat* vmap = ph.vignetting;
  const Packed& pk = packed_[level][c];
  const float k_huber = static_cast<float>(photo_.huber);
  const float c2 = static_cast<float>(photo_.gradient_c * photo_.gradient_c);
  const double outlier_energy = kPatternSize * huber_energy(cutoff, photo_.huber);
  const double cut_ss = kPatternSize * cutoff * cutoff;
  const bool active = ph.active_illumination;
  const bool lamp_model = active && ph.lamps && !ph.lamps->empty();
  const Mat3 R_th = s.T_target_host.rotation();
  const Vec3 t_th = s.T_target_host.translation();
  const Mat3 R_cb = T_cam_body_[c].rotation();
  const Vec3 t_cb = T_cam_body_[c].translation();
  const Mat3 R = R_cb * R_th;
  const Vec3 t = R_cb * t_th + t_cb;
  const double gain = ph.exposure_ratio * std::exp(s.affine[c].x());
  const double b_t = s.affine[c].y();
  const float white = static_cast<float>(std::min(ph.white_level, 1e30));
  const size_t stride = im.step1();
  const size_t vstride = vmap ? vmap->step1() : 0;
  int off[kPatternSize], voff[kPatternSize];
  for (int k = 0; k < kPatternSize; ++k) {
    off[k] = kPattern[k][1] * static_cast<int>(stride) + kPattern[k][0];
    voff[k] = kPattern[k][1] * static_cast<int>(vstride) + kPattern[k][0];
  }
  const bool level0_flow = level == 0 && flow;
  const Vec3 t_rf = R_cb * t_th + t_cb;
  Eigen::Matrix<double, 8, 8>* Hc = &sums->H;
  Eigen::Matrix<double, 8, 1>* bc = &sums->b;
  for (int i = begin; i < end; ++i) {
    const double* g = &pk.geo[4 * i];
    const Vec3 P(g[0], g[1], g[2]);
    const double rho = g[3];
    const Vec3 X = R * P + t * rho;
    Vec2 uv;
    Mat23 d_uv_d_X;
    if (!project(X, &uv, build ? &d_uv_d_X : nullptr)) continue;
    if (!std::isfinite(uv.x()) || !std::isfinite(uv.y())) continue;
    const double fu = std::floor(uv.x()), fv = std::floor(uv.y());
    // The pattern's 2x2 supports must lie inside the image (and the vignetting map).
    if (!(fu - kPatternRadius >= 0 && fv - kPatternRadius >= 0 && fu + kPatternRadius + 1 < im.cols &&
          fv + kPatternRadius + 1 < im.rows))
      continue;
    if (vmap && !(fu + kPatternRadius + 1 < vmap->cols && fv + kPatternRadius + 1 < vmap->rows)) continue;
    const int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
    const float wx = static_cast<float>(uv.x() - fu), wy = static_cast<float>(uv.y() - fv);
    // Light factor.
    double sf = 1.0;
    Eigen::RowVector3d d_s_d_X = Eigen::RowVector3d::Zero(), d_s_d_n = Eigen::RowVector3d::Zero();
    Vec3 n_body = Vec3::Zero();
    if (lamp_model) {
      const double* lm = &pk.lamp[4 * i];
      if (!(lm[3] > 0)) continue;
      n_body = R_th * Vec3(lm[0], lm[1], lm[2]);
      Eigen::RowVector3d d_E_d_P, d_E_d_n;
      const double E = lamp_irradiance(*ph.lamps, X / rho, R_cb * n_body, build ? &d_E_d_P : nullptr,
                                       build ? &d_E_d_n : nullptr);
      sf = E / lm[3];
      if (build) {
        d_s_d_X = d_E_d_P / (rho * lm[3]);
        d_s_d_n = d_E_d_n / lm[3];
      }
    } else if (active) {
      const double n2 = X.squaredNorm();
      sf = 1.0 / n2;
      d_s_d_X = -2.0 * X.transpose() / (n2 * n2);
    }
    if (uv_out) (*uv_out)[pk.index[i]] = uv;
    const float gs = static_cast<float>(gain * sf), gf = static_cast<float>(gain);
    const float bt = static_cast<float>(b_t);
    // Residuals and the Jacobian coefficients over the pattern.
    float r[kPatternSize], A[kPatternSize], B[kPatternSize], C[kPatternSize], E[kPatternSize], F[kPatternSize],
        wg[kPatternSize];
    const float* base = im.ptr<float>(y0) + x0;
    // Vignetting at the same coordinates as the image: the same weights, its own stride.
    const float* vbase = vmap ? vmap->ptr<float>(y0) + x0 : nullptr;
    const float* hp = &pk.host[8 * i];
    float ss = 0;
    for (int k = 0; k < kPatternSize; ++k) {
      const float* q = base + off[k];
      const float d0 = q[1] - q[0], d1 = q[stride + 1] - q[stride];
      const float top = q[0] + wx * d0, bottom = q[stride] + wx * d1;
      const float v = top + wy * (bottom - top);
      const float gx = (1.f - wy) * d0 + wy * d1, gy = bottom - top;
      float vt = 1.f, dvu = 0.f, dvv = 0.f;
      if (vbase) {
        const float* m = vbase + voff[k];
        const float e0 = m[1] - m[0], e1 = m[vstride + 1] - m[vstride];
        const float mt = m[0] + wx * e0, mb = m[vstride] + wx * e1;
        vt = mt + wy * (mb - mt);
        dvu = (1.f - wy) * e0 + wy * e1;
        dvv = mb - mt;
      }
      const float host = hp[k] * vt;
      const float predicted = gs * host + bt;
      const bool clipped = predicted > white;
      r[k] = v - (clipped ? white : predicted);
      ss += r[k] * r[k];
      wg[k] = c2 / (c2 + gx * gx + gy * gy);
      if (clipped) {
        A[k] = gx;
        B[k] = gy;
        C[k] = E[k] = F[k] = 0.f;
      } else {
        A[k] = gx - gs * hp[k] * dvu;
        B[k] = gy - gs * hp[k] * dvv;
        C[k] = -gf * host;
        E[k] = -gs * host;
        F[k] = -1.f;
      }
    }
    ++sums->points;
    if (ss > cut_ss) {
      sums->energy += outlier_energy;
      continue;
    }
    if (outlier) (*outlier)[pk.index[i]] = false;
    ++sums->inlier_points;
    float M[15] = {}, gvec[5] = {};
    float en = 0;
    for (int k = 0; k < kPatternSize; ++k) {
      const float a = std::abs(r[k]);
      const float wh = a <= k_huber ? 1.f : k_huber / a;
      en += wg[k] * (a <= k_huber ? r[k] * r[k] : 2.f * k_huber * a - k_huber * k_huber);
      const float w = wg[k] * wh;
      const float z[5] = {A[k], B[k], C[k], E[k], F[k]};
      int m = 0;
      for (int p = 0; p < 5; ++p) {
        const float wz = w * z[p];
        gvec[p] += wz * r[k];
        for (int q = p; q < 5; ++q) M[m++] += wz * z[q];
      }
    }
    sums->energy += en;
    if (level0_flow) {
      sums->flow += std::hypot(uv.x() - pk.u[2 * i], uv.y() - pk.u[2 * i + 1]);
      const Vec3 Xr = R_cb * P + t_rf * rho;
      Vec2 q;
      if (project(Xr, &q, nullptr)) sums->flow_rf += std::hypot(q.x() - pk.u[2 * i], q.y() - pk.u[2 * i + 1]);
    }
    if (!build) continue;
    // d X / d pose = [R_cb rho, -hat(R_cb Y)], R_cb Y = X - t_cb rho.
    Eigen::Matrix<double, 3, 6> d_X_d_pose;
    d_X_d_pose.leftCols<3>() = R_cb * rho;
    d_X_d_pose.rightCols<3>() = -hat(X - t_cb * rho) * R_cb;
    Eigen::Matrix<double, 3, 6> D;
    D.topRows<2>() = d_uv_d_X * d_X_d_pose;
    if (active) {
      D.row(2) = d_s_d_X * d_X_d_pose;
      if (lamp_model) D.row(2).rightCols<3>() -= d_s_d_n * R_cb * hat(n_body);
    } else {
      D.row(2).setZero();
    }
    Eigen::Matrix<double, 5, 5> Ms;
    int m = 0;
    for (int p = 0; p < 5; ++p)
      for (int q = p; q < 5; ++q, ++m) Ms(p, q) = Ms(q, p) = M[m];
    const Eigen::Matrix<double, 6, 3> DtM = D.transpose() * Ms.topLeftCorner<3, 3>();
    Hc->topLeftCorner<6, 6>().noalias() += DtM * D;
    Hc->topRightCorner<6, 2>().noalias() += D.transpose() * Ms.topRightCorner<3, 2>();
    Hc->bottomRightCorner<2, 2>() += Ms.bottomRightCorner<2, 2>();
    bc->head<6>().noalias() += D.transpose() * Eigen::Vector3d(gvec[0], gvec[1], gvec[2]);
    (*bc)(6) += gvec[3];
    (*bc)(7) += gvec[4];
  }
}

void Tracker::evaluate_chunks(int level, const FramePyramids& target, const TrackState& s, double cutoff,
                              bool build, bool flow) const {
  const std::vector<Chunk>& chunks = chunks_[level];
  const int n = static_cast<int>(chunks.size());
  if (static_cast<int>(chunk_sums_.size()) < n) chunk_sums_.resize(n);
  auto run = [&](int i) {
    const Chunk& ch = chunks[i];
    chunk_sums_[i].clear();
    evaluate_packed(level, ch.cam, ch.begin, ch.end, target, s, cutoff, build, flow, &chunk_sums_[i]);
  };
  if (!threads_ || n < 2) {
    for (int i = 0; i < n; ++i) run(i);
    return;
  }
  // One chunk per task: each writes only its own sums, so the split cannot change the result.
  threads_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, n, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int i = r.begin(); i < r.end(); ++i) run(i);
        },
        tbb::simple_partitioner());
  });
}

// The per-point reference path (evaluate_point, double), one camera at a time.
void Tracker::evaluate_reference(int level, int c, const FramePyramids& target, const TrackState& s, double cutoff,
                                 bool build, ChunkSums* sums) const {
  const CameraPyramid& tp = target.cams[c];
  if (level >= tp.levels()) return;
  const double k = photo_.huber;
  const double c2 = photo_.gradient_c * photo_.gradient_c;
  const double outlier_energy = kPatternSize * huber_energy(cutoff, k);
  const SE3 T_rf(Quat::Identity(), s.T_target_host.translation());
  const Camera& cam = tp.camera[level];
  const cv::Mat& im = tp.image[level];
  const SE3& T_bc = rig_.cameras[c].T_body_cam;
  const TargetPhotometry ph = photometry(c, tp, level);
  PointResidual pr;
  for (const RefPoint& p : levels_[level][c]) {
    if (!evaluate_point(p, T_cam_body_[c], s.T_target_host, T_bc, cam, im, ph, s.affine[c], &pr, build)) continue;
    ++sums->points;
    double ss = 0;
    for (int i = 0; i < kPatternSize; ++i) ss += pr.r[i] * pr.r[i];
    if (ss > kPatternSize * cutoff * cutoff) {
      sums->energy += outlier_energy;
      continue;
    }
    ++sums->inlier_points;
    for (int i = 0; i < kPatternSize; ++i) {
      const double r = pr.r[i];
      const double wg = c2 / (c2 + pr.grad_sq[i]);
      const double wh = std::abs(r) <= k ? 1.0 : k / std::abs(r);
      sums->energy += wg * huber_energy(r, k);
      if (build) {
        Eigen::Matrix<double, 8, 1> J;
        J.head<6>() = pr.d_r_d_pose.row(i).transpose();
        J.tail<2>() = pr.d_r_d_affine.row(i).transpose();
        const double w = wg * wh;
        sums->H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
        sums->b += (w * r) * J;
      }
    }
    if (level == 0) {
      const Vec2 u0 = p.u;
      sums->flow += (pr.u_target - u0).norm();
      const Vec3 Pb = T_bc.rotation() * p.bearing + T_bc.translation() * p.rho;
      const Vec3 X = T_cam_body_[c].rotation() * (T_rf.rotation() * Pb + T_rf.translation() * p.rho) +
                     T_cam_body_[c].translation() * p.rho;
      Vec2 q;
      if (cam.project(X, &q)) sums->flow_rf += (q - u0).norm();
    }
  }
}

void Tracker::evaluate(int level, const FramePyramids& target, const TrackState& s, const TrackState& prior,
                       double cutoff, bool build, Accum* acc, bool reference_path, bool flow) const {
  if (build && level < static_cast<int>(evaluations_.size())) ++evaluations_[level];
  const int ncam = rig_.size();
  const int dim = 6 + 2 * ncam;
  if (build) {
    acc->H.setZero(dim, dim);
    acc->b.setZero(dim);
  }
  acc->energy = 0;
  acc->residuals = acc->inlier_residuals = acc->points = acc->inlier_points = 0;
  acc->inliers_per_camera.assign(ncam, 0);
  acc->flow = acc->flow_rf = 0;
  if (!reference_path) evaluate_chunks(level, target, s, cutoff, build, flow);
  size_t next_chunk = 0;
  const std::vector<Chunk>& chunks = chunks_[level];
  ChunkSums cs;
  for (int c = 0; c < ncam; ++c) {
    // The camera's sums: its chunks added in order (the same order whatever ran them).
    cs.clear();
    if (reference_path) evaluate_reference(level, c, target, s, cutoff, build, &cs);
    for (; next_chunk < chunks.size() && chunks[next_chunk].cam == c && !reference_path; ++next_chunk) {
      const ChunkSums& part = chunk_sums_[next_chunk];
      if (build) {
        cs.H += part.H;
        cs.b += part.b;
      }
      cs.energy += part.energy;
      cs.flow += part.flow;
      cs.flow_rf += part.flow_rf;
      cs.points += part.points;
      cs.inlier_points += part.inlier_points;
    }
    acc->energy += cs.energy;
    acc->flow += cs.flow;
    acc->flow_rf += cs.flow_rf;
    acc->points += cs.points;
    acc->inlier_points += cs.inlier_points;
    acc->inliers_per_camera[c] += cs.inlier_points;
    acc->residuals += kPatternSize * cs.points;
    acc->inlier_residuals += kPatternSize * cs.inlier_points;
    const int ai = 6 + 2 * c;
    if (build) {
      Eigen::Matrix<double, 8, 8>& Hc = cs.H;
      Hc.triangularView<Eigen::Lower>() = Hc.transpose();
      acc->H.topLeftCorner<6, 6>() += Hc.topLeftCorner<6, 6>();
      acc->H.block<6, 2>(0, ai) += Hc.topRightCorner<6, 2>();
      acc->H.block<2, 6>(ai, 0) += Hc.bottomLeftCorner<2, 6>();
      acc->H.block<2, 2>(ai, ai) += Hc.bottomRightCorner<2, 2>();
      acc->b.head<6>() += cs.b.head<6>();
      acc->b.segment<2>(ai) += cs.b.tail<2>();
    }
    // Weak prior keeps the affine parameters of textureless or unseen cameras determined.
    const Vec2 d = s.affine[c] - prior.affine[c];
    acc->energy += opt_.affine_prior_a * d.x() * d.x() + opt_.affine_prior_b * d.y() * d.y();
    if (build) {
      acc->H(ai, ai) += opt_.affine_prior_a;
      acc->H(ai + 1, ai + 1) += opt_.affine_prior_b;
      acc->b(ai) += opt_.affine_prior_a * d.x();
      acc->b(ai + 1) += opt_.affine_prior_b * d.y();
    }
  }
  if (acc->inlier_points > 0) {
    acc->flow /= acc->inlier_points;
    acc->flow_rf /= acc->inlier_points;
  }
}

Tracker::Linearization Tracker::linearize(int level, const FramePyramids& target, const TrackState& state,
                                          bool reference_path, double cutoff) const {
  Accum acc;
  evaluate(level, target, state, state, cutoff > 0 ? cutoff : photo_.outlier_threshold, true, &acc, reference_path);
  Linearization lin;
  lin.H = acc.H;
  lin.b = acc.b;
  lin.energy = acc.energy;
  lin.points = acc.points;
  lin.inlier_points = acc.inlier_points;
  return lin;
}

TrackState Tracker::apply(const TrackState& s, const Eigen::VectorXd& dx) const {
  TrackState n = s;
  n.T_target_host = SE3::exp(dx.head<6>()) * s.T_target_host;
  for (int c = 0; c < rig_.size(); ++c) n.affine[c] += dx.segment<2>(6 + 2 * c);
  return n;
}

Tracker::Accum Tracker::optimize_level(int level, const FramePyramids& target, TrackState* s,
                                       const TrackState& prior, int iterations, double* cutoff) const {
  Accum cur;
  evaluate(level, target, *s, prior, *cutoff, true, &cur);
  for (int rep = 0; rep < 3; ++rep) {
    if (cur.points == 0 || cur.inlier_points >= (1.0 - opt_.outlier_repeat_ratio) * cur.points) break;
    *cutoff *= 2.0;
    evaluate(level, target, *s, prior, *cutoff, true, &cur);
  }
  double lambda = opt_.lambda_init;
  for (int it = 0; it < iterations; ++it) {
    if (cur.inlier_points < 6) break;
    Eigen::MatrixXd A = cur.H;
    A.diagonal() *= (1.0 + lambda);
    A.diagonal().array() += 1e-9;
    const Eigen::VectorXd dx = A.ldlt().solve(-cur.b);
    if (!dx.allFinite()) break;
    // Converged when the step moves the points by less than tracker.converged_px level pixels (rotation
    // by f |w|, translation by f rho_mean |v|) and changes no gain by more than 0.1 % and no
    // offset by more than 0.05 intensity units: further iterations only cost time. (The old
    // test, |dx| < 1e-4 with metres, radians and intensity offsets in one norm, held the
    // translation to ~0.003 px and b to 1e-3 and ran every level to its iteration limit.)
    const double f = level < static_cast<int>(focal_.size()) ? focal_[level] : 1.0;
    const double moved = f * (dx.segment<3>(3).norm() + rho_mean_ * dx.head<3>().norm());
    bool small = moved < opt_.converged_px;
    for (int c = 0; c < rig_.size() && small; ++c)
      small = std::abs(dx(6 + 2 * c)) < 1e-3 && std::abs(dx(7 + 2 * c)) < 0.05;
    TrackState cand = apply(*s, dx);
    Accum next;
    evaluate(level, target, cand, prior, *cutoff, true, &next);
    if (next.points > 0 && next.mean() < cur.mean()) {
      *s = cand;
      cur = std::move(next);
      lambda = std::max(lambda * 0.25, 1e-7);
      if (small) break;
    } else {
      // A small step that does not lower the energy, while the damping is still weak (the step
      // is at least half the Gauss-Newton step): the minimum within noise. Rejections from here
      // would only raise lambda until the iterations run out.
      if (small && lambda <= 1.0) break;
      lambda = lambda == 0 ? 1e-4 : lambda * 4.0;
      if (lambda > 1e5) break;
    }
  }
  return cur;
}

TrackResult Tracker::track(const FramePyramids& target, const TrackState& init, int coarsest) const {
  TrackResult res;
  res.state = init;
  if (levels_.empty()) {
    res.failure = "no reference";
    return res;
  }
  int top = num_levels() - 1;
  for (const auto& c : target.cams) top = std::min(top, c.levels() - 1);
  if (coarsest >= 0) top = std::min(top, coarsest);
  TrackState s = init;
  Accum acc;
  int last_level = -1;
  double cutoff = photo_.outlier_threshold;
  for (int l = top; l >= 0; --l) {
    cutoff = photo_.outlier_threshold;
    const int iters = l < static_cast<int>(opt_.iterations.size()) ? static_cast<int>(opt_.iterations[l]) : 10;
    acc = optimize_level(l, target, &s, init, iters, &cutoff);
    last_level = l;
    if (!s.T_target_host.is_finite()) break;
  }
  if (last_level == 0) {
    // The mean flows of the accepted state: the same points and cut as its accumulation, evaluated
    // once here instead of in every LM step.
    Accum flows;
    evaluate(0, target, s, init, cutoff, false, &flows, false, true);
    acc.flow = flows.flow;
    acc.flow_rf = flows.flow_rf;
  }
  res.state = s;
  res.num_points = acc.points;
  res.inlier_points = acc.inlier_points;
  res.num_residuals = acc.inlier_residuals;
  res.inliers_per_camera = acc.inliers_per_camera;
  res.mean_flow = acc.flow;
  res.mean_flow_rotation_free = acc.flow_rf;
  res.rmse = std::sqrt(acc.mean());
  // Pose uncertainty after eliminating the affine parameters.
  res.translation_std_m = res.rotation_std_deg = 1e30;
  if (acc.H.rows() > 6) {
    const int na = static_cast<int>(acc.H.rows()) - 6;
    const Eigen::MatrixXd Haa = acc.H.bottomRightCorner(na, na);
    const Eigen::MatrixXd Hpa = acc.H.topRightCorner(6, na);
    const Mat6 S = acc.H.topLeftCorner<6, 6>() - Hpa * Haa.ldlt().solve(Hpa.transpose());
    Eigen::SelfAdjointEigenSolver<Mat6> es(S);
    if (es.info() == Eigen::Success && es.eigenvalues().minCoeff() > 1e-12 * std::max(1.0, es.eigenvalues().maxCoeff())) {
      const Mat6 cov = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose() *
                       std::max(1.0, acc.mean());
      res.translation_std_m = std::sqrt(cov.topLeftCorner<3, 3>().diagonal().maxCoeff());
      res.rotation_std_deg = std::sqrt(cov.bottomRightCorner<3, 3>().diagonal().maxCoeff()) * 180.0 / M_PI;
    }
  }
  bool affine_ok = true;
  for (const Vec2& a : s.affine) affine_ok = affine_ok && a.allFinite() && std::abs(a.x()) <= opt_.max_affine_a;
  if (!s.T_target_host.is_finite() || !std::isfinite(res.rmse)) {
    res.failure = "non-finite";
  } else if ((s.T_target_host * init.T_target_host.inverse()).translation().norm() > opt_.max_step_m) {
    // Measured from the initial guess, not from the keyframe: a keyframe several frames back
    // (KITTI: 1.2 m per frame) is no sign of divergence, a jump away from the prediction is.
    res.failure = "diverged (translation)";
  } else if (!affine_ok) {
    res.failure = "diverged (affine)";
  } else if (res.inlier_points < opt_.min_inliers) {
    res.failure = "too few inliers";
  } else if (res.inlier_points < opt_.min_inlier_ratio * res.num_points) {
    res.failure = "mostly outliers";
  } else if (!(res.translation_std_m <= opt_.max_translation_std_m) ||
             !(res.rotation_std_deg <= opt_.max_rotation_std_deg)) {
    res.failure = "pose not constrained";
  } else {
    res.ok = true;
  }
  return res;
}

double Tracker::screen(const FramePyramids& target, TrackState* state, int iterations) const {
  if (levels_.empty()) return 1e30;
  int top = num_levels() - 1;
  for (const auto& c : target.cams) top = std::min(top, c.levels() - 1);
  double cutoff = photo_.outlier_threshold;
  const TrackState prior = *state;
  Accum acc = optimize_level(top, target, state, prior, iterations, &cutoff);
  // Normalise by the cut reached so that a hypothesis needing a doubled cut ranks lower.
  return acc.points > 0 ? acc.mean() * (cutoff / photo_.outlier_threshold) : 1e30;
}

std::vector<std::vector<bool>> Tracker::outliers(const FramePyramids& target, const TrackState& s,
                                                 std::vector<std::vector<Vec2>>* uv) const {
  std::vector<std::vector<bool>> out(rig_.size());
  if (uv) uv->assign(rig_.size(), {});
  const Vec2 nan(std::nan(""), std::nan(""));
  if (levels_.empty()) return out;
  // The fast path at level 0 without Jacobians: a point is an outlier unless it projects with its
  // pattern inside the image and its pattern error stays under the cut.
  ChunkSums sums;
  for (int c = 0; c < rig_.size(); ++c) {
    int size = 0;
    for (const RefPoint& p : levels_[0][c]) size = std::max(size, p.index + 1);
    out[c].assign(size, false);
    for (const RefPoint& p : levels_[0][c]) out[c][p.index] = true;  // until shown to be an inlier
    if (uv) (*uv)[c].assign(size, nan);
    sums.clear();
    evaluate_packed(0, c, 0, static_cast<int>(levels_[0][c].size()), target, s, photo_.outlier_threshold, false, false,
                    &sums,
                    &out[c], uv ? &(*uv)[c] : nullptr);
  }
  return out;
}

}  // namespace mcvo::vo
