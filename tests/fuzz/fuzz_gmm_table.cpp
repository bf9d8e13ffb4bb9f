// The GMM's CSV input (experiments/harness: Table::read_csv, Table::number, table_matrix and the
// study `mcvo gmm` runs on it). Input: the CSV file. Small fits only (k = 2, one restart, 20
// iterations) so that the fuzzer spends its time in the reader.
#include "experiments/harness/gmm.hpp"
#include "experiments/harness/gmm_report.hpp"
#include "experiments/harness/table.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::harness;
  using namespace mcvo::fuzz;
  const std::filesystem::path file = scratch_dir() / "frames.csv";
  write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
  expect_input_error("gmm table", [&] {
    const Table t = Table::read_csv(file.string());
    for (size_t r = 0; r < t.rows(); ++r)
      for (size_t c = 0; c < t.columns().size(); ++c) expect_input_error("Table::number", [&] { (void)t.number(r, c); });
    std::vector<std::string> cols;
    for (const char* c : {"num_observations", "pos_err_m", "rot_err_deg"})
      if (t.has(c)) cols.push_back(c);
    if (cols.empty() || t.rows() > 200) return;
    GmmOptions o;
    o.k = 2;
    o.restarts = 1;
    o.max_iter = 20;
    (void)run_gmm_study(t, cols, o, &t);
  });
  return 0;
}
