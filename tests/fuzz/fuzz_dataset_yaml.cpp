// The dataset's YAML files as DatasetReader::open reads them (sim/dataset): a camera's sensor.yaml
// (EuRoC keys plus mcvo's), mav0/body.yaml (lamps) and the copied scenario.yaml. Input: first
// byte selects the file (mod 4: 0 cam0/sensor.yaml, 1 cam1/sensor.yaml, 2 body.yaml, 3
// scenario.yaml), the rest is its content; the other files of the dataset stay valid.
// (Kalibr's camchain.yaml is written, never read: no reader to fuzz.)
#include "sim/dataset.hpp"
#include "tests/fuzz/dataset_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::fuzz;
  static const std::filesystem::path root = write_valid_euroc();
  if (size < 1) return 0;
  const char* files[] = {"mav0/cam0/sensor.yaml", "mav0/cam1/sensor.yaml", "mav0/body.yaml", "scenario.yaml"};
  const std::filesystem::path target = root / files[data[0] % 4];
  write_file(target, std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  expect_input_error("DatasetReader::open (yaml)", [&] { (void)mcvo::DatasetReader::open(root.string()); });
  // Put the valid file back for the next input.
  switch (data[0] % 4) {
    case 0: write_file(target, valid_sensor_yaml(0)); break;
    case 1: write_file(target, valid_sensor_yaml(1)); break;
    case 2: write_file(target, kValidBodyYaml); break;
    default: write_file(target, "lighting: nir\nduration_s: 1\n"); break;
  }
  return 0;
}
