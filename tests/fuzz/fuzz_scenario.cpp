// Scenario files and `--set` values (core/config + sim/scenario). Input: the scenario YAML, then
// optionally a line "%%" followed by one `--set` assignment (key.path=value) per line.
#include "sim/scenario.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mcvo::fuzz;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> parts = split_parts(text);
  std::vector<std::string> overrides;
  for (size_t i = 1; i < parts.size(); ++i)
    for (const std::string& l : lines_of(parts[i])) overrides.push_back(l);
  const std::filesystem::path file = scratch_dir() / "scenario.yaml";
  write_file(file, parts[0]);
  expect_input_error("load_scenario", [&] {
    const mcvo::Scenario s = mcvo::load_scenario(file.string(), overrides);
    (void)mcvo::scenario_to_yaml(s);
  });
  // The in-memory reader (datasets carry their scenario.yaml) takes the same text.
  expect_input_error("load_scenario_string", [&] { (void)mcvo::load_scenario_string(parts[0], "fuzz.yaml"); });
  return 0;
}
