#pragma once
// The per-frame tracking contract shared by the VO (which writes frames.csv) and the harness
// (which reads it): the names of the stages and qualities, and what they mean. Both sides include
// this header so that a renamed stage cannot silently break the counts (docs/harness.md,
// "Tracking: stages, segments, resets").
//
//   stage initialising: the VO has had no pose yet and tries to start its first segment.
//   stage tracking:     the frame is tracked against a keyframe of the current segment.
//   stage relocalising: the VO lost its pose earlier and tries to start a new segment.
//   quality good|bad:   the frame has a pose (bad: tracked with a high photometric error).
//   quality lost:       the frame has no pose.
//
// A segment is a maximal run of consecutive frames with a pose; it starts at a frame of stage
// initialising (the first) or relocalising (every later one). A reset is a lost frame right after
// a frame with a pose: the segment ended and the VO has to start again. Lost frames are counted
// as frames without a pose, whatever their stage.
#include <string_view>

namespace mcvo::tracking {

inline constexpr std::string_view kStageInitialising = "initialising";
inline constexpr std::string_view kStageTracking = "tracking";
inline constexpr std::string_view kStageRelocalising = "relocalising";

inline constexpr std::string_view kQualityGood = "good";
inline constexpr std::string_view kQualityBad = "bad";
inline constexpr std::string_view kQualityLost = "lost";

inline bool is_stage(std::string_view s) {
  return s == kStageInitialising || s == kStageTracking || s == kStageRelocalising;
}
inline bool is_quality(std::string_view q) { return q == kQualityGood || q == kQualityBad || q == kQualityLost; }
// The stages a segment may start in.
inline bool starts_segment(std::string_view stage) {
  return stage == kStageInitialising || stage == kStageRelocalising;
}

}  // namespace mcvo::tracking
