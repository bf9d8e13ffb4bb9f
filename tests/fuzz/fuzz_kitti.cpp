// The KITTI odometry layout as DatasetReader::open reads it (sim/dataset): calib.txt (P0/P1,
// labelled or not), times.txt and poses.txt (with the times). Input: first byte selects the
// file (mod 3: 0 calib.txt, 1 times.txt, 2 poses.txt), the rest is its content; the other files
// and the three 8x8 image pairs stay valid.
#include "sim/dataset.hpp"
#include "tests/fuzz/dataset_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::fuzz;
  static const std::filesystem::path root = write_valid_kitti();
  if (size < 1) return 0;
  const int which = data[0] % 3;
  const char* files[] = {"calib.txt", "times.txt", "poses.txt"};
  const char* valid[] = {kValidCalib, kValidTimes, kValidPoses};
  const std::filesystem::path target = root / files[which];
  write_file(target, std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  expect_input_error("DatasetReader::open (kitti)", [&] { (void)mcvo::DatasetReader::open(root.string()); });
  write_file(target, valid[which]);
  return 0;
}
