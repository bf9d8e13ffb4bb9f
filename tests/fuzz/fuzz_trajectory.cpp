// Trajectory readers (core/trajectory_io): TUM, KITTI poses (with or without a times file), EuRoC
// ground-truth CSV, and format detection. Input: first byte selects the reader (low 2 bits: 0 tum,
// 1 kitti, 2 euroc, 3 detect; bit 2: keep the first of duplicate stamps); the rest is the file,
// and for KITTI a line "%%" followed by the times file.
#include "core/trajectory_io.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo;
  using namespace mcvo::fuzz;
  if (size < 1) return 0;
  const uint8_t mode = data[0];
  const std::vector<std::string> parts = split_parts(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  const std::filesystem::path file = scratch_dir() / "traj.txt", times = scratch_dir() / "times.txt";
  write_file(file, parts[0]);
  TrajectoryReadOptions o;
  o.keep_first_of_duplicate_stamps = (mode & 4) != 0;
  if (parts.size() > 1) {
    write_file(times, parts[1]);
    o.kitti_times_path = times.string();
  }
  expect_input_error("read_trajectory", [&] {
    TrajectoryFormat f = TrajectoryFormat::kTum;
    switch (mode & 3) {
      case 0: f = TrajectoryFormat::kTum; break;
      case 1: f = TrajectoryFormat::kKitti; break;
      case 2: f = TrajectoryFormat::kEuroc; break;
      default: f = detect_trajectory_format(file.string()); break;
    }
    int dropped = 0;
    const Trajectory t = read_trajectory(file.string(), f, o, &dropped);
    for (const StampedPose& p : t)
      if (!p.T_world_body.matrix().allFinite()) {
        std::fprintf(stderr, "\n==FINDING== read_trajectory returned a non-finite pose\n");
        std::abort();
      }
  });
  return 0;
}
