#include "vo/system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <time.h>

#include "core/tracking_contract.hpp"
#include "vo/depth_init.hpp"
#include "vo/rig_stereo.hpp"
#include "vo/local_mapper.hpp"
#include "vo/selection.hpp"
#include "vo/tracker.hpp"

namespace mcvo::vo {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the calling thread (ms): what tracking costs whatever else the machine runs.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// T^s for a rigid motion (s >= 0), through the tangent space.
SE3 scale_motion(const SE3& T, double s) { return SE3::exp(T.log() * s); }

}  // namespace

const char* to_string(Quality q) {
  switch (q) {
    case Quality::kGood: return tracking::kQualityGood.data();
    case Quality::kBad: return tracking::kQualityBad.data();
    case Quality::kLost: return tracking::kQualityLost.data();
  }
  return "?";
}
const char* to_string(Stage s) {
  switch (s) {
    case Stage::kInitialising: return tracking::kStageInitialising.data();
    case Stage::kTracking: return tracking::kStageTracking.data();
    case Stage::kRelocalising: return tracking::kStageRelocalising.data();
  }
  return "?";
}

VoSystem::VoSystem(const Rig& rig, const VoOptions& options) : rig_(rig), options_(options) {
  const std::string e = options.check();
  if (!e.empty()) throw std::invalid_argument(e);
  const std::string r = rig.check();
  if (!r.empty()) throw std::invalid_argument(r);
  // Lamps listed in the rig's calibration are on (the renderer lists them for nir only).
  if (options_.photometric.rig_lamps && !rig_.illuminators.empty()) options_.photometric.active_illumination = true;
  pyramid_levels_ = options_.pyramid.levels;
  for (const auto& c : rig_.cameras)
    pyramid_levels_ = std::min(pyramid_levels_, options_.pyramid.levels_for(c.camera.width(), c.camera.height(),
                                                                           options_.photometric.active_illumination));
  if (options_.photometric.calibration) photometric_ = PhotometricModel(rig_, pyramid_levels_);
  // Fixed by the rig's geometry: declared pairs, else the cameras whose views overlap.
  stereo_partners_ = stereo_partners(rig_, options_.depth.pair_min_overlap);
  tracker_ = std::make_unique<Tracker>(rig_, options_.photometric, options_.tracker);
  mapper_ = std::make_unique<LocalMapper>(rig_, options_);
}

VoSystem::~VoSystem() = default;

bool VoSystem::mapper_optimizer_available() const { return mapper_->optimizer_available(); }
double VoSystem::mapper_total_ms() const { return mapper_->total_ms(); }
int VoSystem::mapper_runs() const { return mapper_->runs(); }
int VoSystem::mapper_dropped() const { return mapper_->dropped(); }
std::vector<long> VoSystem::tracker_evaluations() const { return tracker_->evaluations(); }

void VoSystem::finish() {
  mapper_->wait();
  apply_mapper_updates();
}

Trajectory VoSystem::trajectory() const {
  Trajectory t;
  for (const auto& s : statuses_)
    if (s.has_pose) t.push_back({s.t_ns, s.T_world_body});
  return t;
}

Trajectory VoSystem::segment_trajectory(int segment) const {
  Trajectory t;
  for (const auto& s : statuses_)
    if (s.has_pose && s.segment == segment) t.push_back({s.t_ns, s.T_world_body});
  return t;
}

void VoSystem::apply_mapper_updates() {
  MapperUpdate up;
  if (!mapper_->latest(mapper_sequence_, &up)) return;
  mapper_sequence_ = up.sequence;
  if (!reference_) return;
  const auto p = up.poses.find(reference_->id);
  if (p == up.poses.end()) return;
  reference_->T_world_body = p->second;
  const auto a = up.affine.find(reference_->id);
  bool changed = false;
  if (a != up.affine.end() && a->second.size() == reference_->affine.size()) {
    for (size_t c = 0; c < a->second.size(); ++c)
      changed = changed || a->second[c].b != reference_->affine[c].b;  // the host pattern holds I_h - b_h
    reference_->affine = a->second;
  }
  for (int c = 0; c < rig_.size(); ++c)
    for (size_t i = 0; i < reference_->points[c].size(); ++i) {
      const auto it = up.rho.find({reference_->id, c, static_cast<int>(i)});
      if (it == up.rho.end()) continue;
      MapPoint& mp = reference_->points[c][i];
      if (it->second > 0) {
        mp.rho = it->second;
      } else {
        mp.active = false;
      }
      changed = true;
    }
  if (changed) tracker_->set_reference(*reference_);
}

bool VoSystem::make_keyframe(const MultiFrame& frame, FramePyramids pyr, const SE3& T_wb,
                             const std::vector<AffineAB>& affine, FrameStatus* st) {
  auto kf = std::make_unique<Keyframe>();
  kf->t_ns = frame.t_ns;
  kf->T_world_body = T_wb;
  kf->affine = affine;
  kf->pyramids = std::move(pyr);
  kf->points.resize(rig_.size());
  int total = 0;
  const bool gt = options_.depth.source == "groundtruth";
  for (int c = 0; c < rig_.size(); ++c) {
    const Camera& cam = rig_.cameras[c].camera;
    add_gradients(&kf->pyramids.cams[c]);
    const auto cands = select_candidates(kf->pyramids.cams[c], options_.selection);
    std::vector<Vec2> px;
    px.reserve(cands.size());
    for (const auto& cd : cands) px.push_back(cd.u);
    std::vector<double> rho(px.size(), 0.0);
    std::vector<Vec3> normals(px.size(), Vec3::Zero());
    if (gt) {
      if (frame.cameras[c].depth_m) {
        rho = groundtruth_depths(*frame.cameras[c].depth_m, cam, px);
        normals = groundtruth_normals(*frame.cameras[c].depth_m, cam, px);
      }
    } else {
      rho = rig_stereo_depths(kf->pyramids, rig_, c, stereo_partners_[c], px, options_.depth);
      if (options_.depth.temporal && reference_) temporal_depths(*reference_, kf->pyramids, T_wb, c, px, &rho);
    }
    for (size_t i = 0; i < px.size(); ++i) {
      MapPoint p;
      p.id = next_point_id_++;
      p.u = px[i];
      p.selection_level = cands[i].selection_level;
      if (!cam.unproject(px[i], &p.bearing)) continue;
      p.rho = rho[i];
      p.normal = normals[i];
      p.active = rho[i] > 0 && std::isfinite(rho[i]);
      total += p.active ? 1 : 0;
      kf->points[c].push_back(p);
    }
  }
  if (total < options_.depth.min_points) {
    st->failure = "too few points with depth (" + std::to_string(total) + ")";
    return false;
  }
  kf->id = next_keyframe_id_++;
  reference_ = std::move(kf);
  tracker_->set_reference(*reference_);
  if (options_.mapper.enabled) {
    mapper_->add_keyframe(*reference_);
    if (!options_.mapper.threaded) apply_mapper_updates();
  }
  // Tracking state against the new reference: no relative gain yet, the keyframe's own offset.
  last_affine_.assign(rig_.size(), Vec2::Zero());
  for (int c = 0; c < rig_.size(); ++c) last_affine_[c].y() = reference_->affine[c].b;
  st->is_keyframe = true;
  st->keyframe_id = reference_->id;
  return true;
}

void VoSystem::temporal_depths(const Keyframe& older, const FramePyramids& pyr, const SE3& T_world_body, int c,
                               const std::vector<Vec2>& px, std::vector<double>* rho) const {
  std::vector<size_t> open;
  std::vector<Vec2> open_px;
  for (size_t i = 0; i < px.size(); ++i)
    if (!((*rho)[i] > 0)) {
      open.push_back(i);
      open_px.push_back(px[i]);
    }
  if (open.empty()) return;
  const SE3& T_bc = rig_.cameras[c].T_body_cam;
  const SE3 T_older_host = (older.T_world_body * T_bc).inverse() * (T_world_body * T_bc);
  const Camera& cam = rig_.cameras[c].camera;
  const std::vector<double> found =
      temporal_stereo_depths(pyr.cams[c], cam, older.pyramids.cams[c], cam, T_older_host, open_px, options_.depth);
  for (size_t k = 0; k < open.size(); ++k)
    if (found[k] > 0) (*rho)[open[k]] = found[k];
}

bool VoSystem::predicted_restart(int64_t t_ns, SE3* T_world_body) const {
  const auto& [t_a, T_a] = before_loss_[0];
  const auto& [t_b, T_b] = before_loss_[1];
  const double dt_ab = ns_to_s(t_b - t_a), gap = ns_to_s(t_ns - t_b);
  if (!(dt_ab > 0 && gap > 0 && gap <= options_.tracker.restart_prediction_max_s)) return false;
  *T_world_body = T_b * scale_motion(T_a.inverse() * T_b, gap / dt_ab);
  return true;
}

void VoSystem::lose(FrameStatus* st, const std::string& why) {
  st->quality = Quality::kLost;
  st->has_pose = false;
  st->failure = why;
  if (!lost_ && segment_ >= 0) ++resets_;
  lost_ = true;
  reference_.reset();
  last_outliers_.clear();
  last_uv_.clear();
  // A failed re-initialisation has no motion of its own: the one before the loss stays.
  if (!recent_.empty()) before_loss_ = std::move(recent_);
  recent_.clear();
  last_good_rmse_ = 0;
  mapper_->reset();
}

FrameStatus VoSystem::process(const MultiFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_ms();
  FrameStatus st;
  st.t_ns = frame.t_ns;
  apply_mapper_updates();
  // Without gradients: only a new keyframe's point selection needs them (make_keyframe adds them).
  FramePyramids pyr = build_frame_pyramids(frame, rig_, pyramid_levels_, &photometric_, false);

  if (!reference_) {
    // (Re)initialise from stereo: a new segment starting where the last one ended. Stage as in
    // core/tracking_contract.hpp: initialising until the first segment, relocalising after.
    st.stage = segment_ < 0 ? Stage::kInitialising : Stage::kRelocalising;
    SE3 T_wb = SE3::identity();
    for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it)
      if (it->has_pose) {
        T_wb = it->T_world_body;
        break;
      }
    // After a short gap the new segment starts where the velocity before the loss predicts, and
    // keeps that velocity as its motion model: frames lost in a fast turn were otherwise followed
    // by a keyframe at a stale pose and a next frame tried only with straight-ahead hypotheses.
    const bool predict = before_loss_.size() == 2 && predicted_restart(frame.t_ns, &T_wb);
    std::vector<AffineAB> aff(rig_.size());
    st.track_ms = ms_since(t0);
    st.track_cpu_ms = thread_cpu_ms() - cpu0;
    if (make_keyframe(frame, std::move(pyr), T_wb, aff, &st)) {
      ++segment_;
      lost_ = false;
      st.quality = Quality::kGood;
      st.has_pose = true;
      st.T_world_body = T_wb;
      if (predict)
        recent_ = {before_loss_.back(), {frame.t_ns, T_wb}};
      else
        recent_ = {{frame.t_ns, T_wb}};
      before_loss_.clear();
    } else {
      const std::string why = st.failure;
      lose(&st, why);
    }
  } else {
    st.stage = Stage::kTracking;
    const Keyframe& ref = *reference_;
    // Constant-velocity prediction in the world, expressed relative to the reference keyframe.
    SE3 T_wb_last = recent_.back().second;
    SE3 motion = SE3::identity();  // body(last) <- body(next), per frame
    if (recent_.size() >= 2) {
      const auto& a = recent_[recent_.size() - 2];
      const auto& b = recent_.back();
      const double dt_ab = ns_to_s(b.first - a.first), dt_bn = ns_to_s(frame.t_ns - b.first);
      motion = a.second.inverse() * b.second;
      if (dt_ab > 0 && dt_bn > 0) motion = scale_motion(motion, dt_bn / dt_ab);
    }
    auto state_for = [&](const SE3& T_last_next) {
      TrackState s;
      s.T_target_host = (T_wb_last * T_last_next).inverse() * ref.T_world_body;
      s.affine = last_affine_;
      return s;
    };
    // The first frame after a (re)initialisation has no good RMSE to compare with yet.
    const double good_rmse = std::max(last_good_rmse_, options_.tracker.min_good_rmse);
    const double limit = last_good_rmse_ > 0 ? options_.tracker.rmse_factor * good_rmse : 1e300;
    TrackResult res = tracker_->track(pyr, state_for(motion));
    st.hypotheses_tried = 1;
    const bool velocity_known = recent_.size() >= 2;
    if (!res.ok || res.rmse > limit || !velocity_known) {
      // Further hypotheses, screened on the coarsest level only; the best gets the full pass.
      std::vector<SE3> hyps;
      if (!velocity_known) {
        // Nothing predicts the motion yet (zero was tried): forward speeds of the vehicle over
        // the frame interval.
        const double dt = ns_to_s(frame.t_ns - recent_.back().first);
        for (double v : options_.tracker.start_speeds_mps) hyps.push_back(SE3(Quat::Identity(), Vec3(v * dt, 0, 0)));
      } else {
        hyps.push_back(scale_motion(motion, 2.0));
        hyps.push_back(scale_motion(motion, 0.5));
        hyps.push_back(SE3::identity());
        const double r = options_.tracker.rotation_hypothesis_deg * M_PI / 180.0;
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              hyps.push_back(motion * SE3(so3_exp(Vec3(dx, dy, dz) * r), Vec3::Zero()));
            }
      }
      if (static_cast<int>(hyps.size()) > options_.tracker.max_hypotheses - 1)
        hyps.resize(std::max(0, options_.tracker.max_hypotheses - 1));
      double best_e = 1e300;
      TrackState best;
      bool have = false;
      for (const SE3& h : hyps) {
        TrackState s = state_for(h);
        const double e = tracker_->screen(pyr, &s, options_.tracker.coarse_screen_iterations);
        ++st.hypotheses_tried;
        if (e < best_e) {
          best_e = e;
          best = s;
          have = true;
        }
      }
      if (have) {
        TrackResult r2 = tracker_->track(pyr, best);
        if ((r2.ok && !res.ok) || (r2.ok == res.ok && r2.rmse < res.rmse)) res = r2;
      }
    }
    st.track_ms = ms_since(t0);
    st.track_cpu_ms = thread_cpu_ms() - cpu0;
    if (!res.ok) {
      lose(&st, res.failure);
    } else {
      st.has_pose = true;
      st.quality = res.rmse <= limit ? Quality::kGood : Quality::kBad;
      st.num_observations = res.num_residuals;
      st.inliers = res.inlier_points;
      st.photometric_rmse = res.rmse;
      st.keyframe_id = ref.id;
      st.tracked_against = ref.id;
      st.T_world_body = ref.T_world_body * res.state.T_target_host.inverse();
      last_outliers_ = tracker_->outliers(pyr, res.state, &last_uv_);
      // The reference RMSE follows every tracked frame (DSO's lastCoarseRMSE): keeping only the
      // last good one made a slow, normal RMSE rise after a keyframe flag every later frame bad
      // and screen all hypotheses each frame (measured 38 of 40 frames, 5-10x the tracking cost).
      last_good_rmse_ = res.rmse;
      last_affine_ = res.state.affine;
      recent_.push_back({frame.t_ns, st.T_world_body});
      if (recent_.size() > 2) recent_.erase(recent_.begin());
      // Keyframe decision: mean flow, rotation-free flow, brightness change, time, inliers.
      const Camera& c0 = rig_.cameras[0].camera;
      const double diag = std::hypot(c0.width(), c0.height());
      double da = 0;
      for (const Vec2& a : res.state.affine) da = std::max(da, std::abs(a.x()));
      const auto& ko = options_.keyframes;
      const double score = res.mean_flow / (ko.flow * diag) +
                           res.mean_flow_rotation_free / (ko.rotation_free_flow * diag) + da / ko.brightness;
      const bool need = score > 1.0 || ns_to_s(frame.t_ns - ref.t_ns) >= ko.max_interval_s ||
                        res.inlier_points < ko.min_inlier_ratio * tracker_->reference_points();
      if (need) {
        // The new keyframe's absolute affine: the reference's a plus the relative estimate, and
        // the frame's own offset b.
        std::vector<AffineAB> aff(rig_.size());
        for (int c = 0; c < rig_.size(); ++c) {
          aff[c].a = ref.affine[c].a + res.state.affine[c].x();
          aff[c].b = res.state.affine[c].y();
        }
        FrameStatus tmp;
        if (!make_keyframe(frame, std::move(pyr), st.T_world_body, aff, &tmp)) {
          // Keep tracking against the old reference; the time bound will retry.
          st.failure = tmp.failure;
        } else {
          st.is_keyframe = true;
          st.keyframe_id = reference_->id;
          last_outliers_.clear();
          last_uv_.clear();
        }
      }
    }
  }
  st.segment = segment_;
  st.resets = resets_;
  st.active_per_camera.assign(rig_.size(), 0);
  if (reference_)
    for (int c = 0; c < rig_.size(); ++c) st.active_per_camera[c] = reference_->num_active(c);
  st.frame_ms = ms_since(t0);
  statuses_.push_back(st);
  return st;
}

}  // namespace mcvo::vo
