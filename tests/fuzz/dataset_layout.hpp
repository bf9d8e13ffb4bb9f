#pragma once
// A small valid dataset in the scratch folder for the dataset targets: EuRoC layout with two
// cameras (sensor.yaml, data.csv, exposures.csv, empty image files: DatasetReader::open only checks
// that they exist), mav0/body.yaml with one lamp, and a KITTI layout (calib.txt, times.txt,
// poses.txt, three 8x8 PNG pairs). A target overwrites one file with the fuzzer's bytes and opens.
#include "core/image.hpp"
#include "sim/image_io.hpp"
#include "tests/fuzz/fuzz_common.hpp"

namespace mcvo::fuzz {

inline std::string valid_sensor_yaml(int index) {
  const std::string tx = index == 0 ? "0" : "-0.5";
  return "%YAML:1.0\n"
         "sensor_type: camera\n"
         "comment: fuzz camera\n"
         "T_BS:\n  cols: 4\n  rows: 4\n"
         "  data: [0, 0, 1, 0,\n         -1, 0, 0, " + tx + ",\n         0, -1, 0, 1.6,\n         0, 0, 0, 1]\n"
         "rate_hz: 20\n"
         "resolution: [64, 48]\n"
         "camera_model: pinhole\n"
         "intrinsics: [32, 32, 32, 24]\n"
         "distortion_model: none\n"
         "distortion_coefficients: [0, 0, 0, 0]\n"
         "name: cam" + std::to_string(index) + "\n"
         "stereo_partner: " + std::to_string(1 - index) + "\n"
         "vignetting_cos4: 0.5\n"
         "response_gamma: 1\n";
}

inline const char* kValidDataCsv = "#timestamp [ns],filename\n1000,1000.png\n2000,2000.png\n3000,3000.png\n";
inline const char* kValidExposuresCsv = "#timestamp [ns],exposure [s]\n1000,0.01\n2000,0.02\n3000,0.005\n";
inline const char* kValidBodyYaml =
    "comment: fuzz body\n"
    "illuminators:\n"
    "  - position: [1, 0, 1]\n    axis: [1, 0, 0]\n    intensity_w_sr: 10\n    cos_inner: 0.9\n    cos_outer: 0.8\n";

// <scratch>/euroc: the files above. Returns the dataset root.
inline std::filesystem::path write_valid_euroc() {
  const std::filesystem::path root = scratch_dir() / "euroc";
  for (int i = 0; i < 2; ++i) {
    const std::filesystem::path cam = root / ("mav0/cam" + std::to_string(i));
    write_file(cam / "sensor.yaml", valid_sensor_yaml(i));
    write_file(cam / "data.csv", kValidDataCsv);
    write_file(cam / "exposures.csv", kValidExposuresCsv);
    for (const char* img : {"1000.png", "2000.png", "3000.png"}) write_file(cam / "data" / img, "");
  }
  write_file(root / "mav0/body.yaml", kValidBodyYaml);
  write_file(root / "scenario.yaml", "lighting: nir\nduration_s: 1\n");
  return root;
}

inline const char* kValidCalib =
    "P0: 32 0 32 0 0 32 24 0 0 0 1 0\n"
    "P1: 32 0 32 -16 0 32 24 0 0 0 1 0\n"
    "P2: 32 0 32 1 0 32 24 0 0 0 1 0\n"
    "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n";
inline const char* kValidTimes = "0.000000e+00\n1.036018e-01\n2.072030e-01\n";
inline const char* kValidPoses =
    "1 0 0 0 0 1 0 0 0 0 1 0\n"
    "1 0 0 0 0 1 0 0 0 0 1 0.5\n"
    "1 0 0 0 0 1 0 0 0 0 1 1.0\n";

// <scratch>/kitti: calib.txt, times.txt, poses.txt, image_0/1 with three 8x8 PNGs each.
inline std::filesystem::path write_valid_kitti() {
  const std::filesystem::path root = scratch_dir() / "kitti";
  write_file(root / "calib.txt", kValidCalib);
  write_file(root / "times.txt", kValidTimes);
  write_file(root / "poses.txt", kValidPoses);
  const Image8 img(8, 8, 100);
  for (const char* side : {"image_0", "image_1"})
    for (const char* name : {"000000.png", "000001.png", "000002.png"}) {
      std::filesystem::create_directories(root / side);
      write_png8((root / side / name).string(), img);
    }
  return root;
}

}  // namespace mcvo::fuzz
