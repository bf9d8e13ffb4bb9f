// Sweep files (experiments/runner/sweep): load_sweep with `--set` overrides, then the grid it
// expands to. Input: the sweep YAML, then optionally a line "%%" and one override per line. The
// scratch folder holds a valid scenario file `scenario.yaml` that sweeps may name.
#include "experiments/runner/sweep.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::runner;
  using namespace mcvo::fuzz;
  static const bool init = [] {
    write_file(scratch_dir() / "scenario.yaml", "duration_s: 1\nlighting: day\n");
    return true;
  }();
  (void)init;
  const std::vector<std::string> parts = split_parts(std::string_view(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> overrides;
  for (size_t i = 1; i < parts.size(); ++i)
    for (const std::string& l : lines_of(parts[i])) overrides.push_back(l);
  const std::filesystem::path file = scratch_dir() / "sweep.yaml";
  write_file(file, parts[0]);
  expect_input_error("load_sweep", [&] {
    const SweepSpec s = load_sweep(file.string(), overrides);
    (void)s.check();
    // The grid is a product of the lists: expand only what stays small.
    const size_t n = std::max<size_t>(1, s.scenarios.size()) * std::max<size_t>(1, s.lightings.size()) *
                     std::max<size_t>(1, s.trajectories.size()) * std::max<size_t>(1, s.seeds.size()) *
                     std::max<size_t>(1, s.camera_sets.size());
    if (n > 4096) return;
    const SweepGrid g = expand_grid(s);
    SweepLayout layout{scratch_dir() / "work", "/bin/true"};
    (void)make_jobs(s, g, layout);
  });
  return 0;
}
