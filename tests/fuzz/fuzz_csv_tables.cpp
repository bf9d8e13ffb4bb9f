// The dataset's CSV tables as DatasetReader::open reads them (sim/dataset): a camera's data.csv
// (timestamp, image file; the images 1000.png, 2000.png, 3000.png exist) and exposures.csv.
// Input: first byte selects the file (mod 4: 0 cam0/data.csv, 1 cam1/data.csv, 2 cam0/exposures.csv,
// 3 cam1/exposures.csv), the rest is its content; the other files stay valid.
#include "sim/dataset.hpp"
#include "tests/fuzz/dataset_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::fuzz;
  static const std::filesystem::path root = write_valid_euroc();
  if (size < 1) return 0;
  const int which = data[0] % 4;
  const std::string cam = "mav0/cam" + std::to_string(which % 2);
  const std::filesystem::path target = root / cam / (which < 2 ? "data.csv" : "exposures.csv");
  write_file(target, std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  expect_input_error("DatasetReader::open (csv)", [&] {
    const auto r = mcvo::DatasetReader::open(root.string());
    (void)r->timestamps();
  });
  write_file(target, which < 2 ? kValidDataCsv : kValidExposuresCsv);
  return 0;
}
