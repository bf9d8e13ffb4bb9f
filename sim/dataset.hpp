#pragma once
// Datasets on disk in the EuRoC ASL layout with N cameras (written and read), plus reading the
// KITTI odometry stereo layout. See docs/dataset.md for files, columns and conventions.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/fs.hpp"
#include "core/image.hpp"
#include "core/trajectory_io.hpp"
#include "sim/ground_truth.hpp"

namespace mcvo {

// Writes into a StagedDirectory beside out_dir; finish() renames it into place, so an
// interrupted run never leaves a dataset that looks complete.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& out_dir, const Rig& rig, const std::string& scenario_yaml);
  // mav0/cam<i>/data/<t_ns>.png (8-bit mono), exposure, optional depth EXR.
  // Throws std::invalid_argument if the frame does not fit the rig or time goes backwards.
  void write_frame(const MultiFrame& frame);
  // Writes the csv/yaml files and ground truth, then renames the dataset into place.
  void finish(const Trajectory& ground_truth, const std::vector<Vec3>& velocities_world, const Trajectory& mocap);
  const std::filesystem::path& staging_path() const { return staged_.path(); }
  const std::filesystem::path& final_path() const { return staged_.final_path(); }
  int frames_written() const { return static_cast<int>(times_.size()); }

 private:
  StagedDirectory staged_;
  Rig rig_;
  std::string scenario_yaml_;
  std::vector<int64_t> times_;
  std::vector<std::vector<double>> exposures_;  // [camera][frame]
  bool depth_ = false;
  bool finished_ = false;
};

// EuRoC layout (synthetic or real) or KITTI odometry stereo layout.
class DatasetReader : public FrameSource {
 public:
  // Throws InputError naming the file that is missing or wrong.
  static std::unique_ptr<DatasetReader> open(const std::string& path);

  const Rig& rig() const override { return rig_; }
  int num_frames() const override { return static_cast<int>(times_.size()); }
  bool next(MultiFrame* out) override;
  // Random access (does not move the stream position).
  void read_frame(int index, MultiFrame* out) const;
  void rewind() { cursor_ = 0; }

  const std::optional<Trajectory>& ground_truth() const { return ground_truth_; }  // T_world_body
  std::string ground_truth_path() const { return ground_truth_path_; }            // "" if none
  const std::optional<Trajectory>& mocap() const { return mocap_; }                // mocap.tum if present
  std::string lighting() const { return lighting_; }         // from scenario.yaml, "" if unknown
  std::string scenario_yaml() const { return scenario_yaml_; }  // the copied scenario, "" if none
  std::string format() const { return format_; }             // "euroc" | "kitti"
  const std::vector<int64_t>& timestamps() const { return times_; }
  const std::string& path() const { return root_; }

 private:
  DatasetReader() = default;
  void open_euroc();
  void open_kitti(const std::string& left, const std::string& right);
  // The file that gives camera i's resolution (sensor.yaml or calib.txt), for messages.
  std::string calibration_file(int camera) const;

  std::string root_, format_;
  Rig rig_;
  std::vector<int64_t> times_;
  std::vector<std::vector<std::string>> images_;  // [frame][camera]
  std::vector<std::vector<std::string>> depths_;  // [frame][camera], "" if none
  std::vector<std::vector<double>> exposures_;    // [frame][camera], 0 if unknown
  std::optional<Trajectory> ground_truth_, mocap_;
  std::string ground_truth_path_, lighting_, scenario_yaml_;
  int cursor_ = 0;
};

// The KITTI body frame: x forward, y left, z up at the left camera centre, so
// T_body_cam0 is this fixed axis permutation (camera z forward, x right, y down).
SE3 kitti_T_body_cam0();

}  // namespace mcvo
