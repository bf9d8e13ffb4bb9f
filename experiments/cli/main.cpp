// mcvo: render, run, score and sweep multi-camera direct VO experiments.
#include <cstdio>
#include <iostream>

#include <string>

#include "core/build_info_json.hpp"
#include "core/cpu.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/cli/commands.hpp"

namespace {

// The first word naming no subcommand where one is required, or "". CLI11 itself would answer
// "A subcommand is required" for `mcvo frobnicate`, which hides the typo.
std::string unknown_subcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    if (current->get_require_subcommand_min() == 0) return "";
    CLI::App* next = nullptr;
    for (CLI::App* sub : current->get_subcommands([](CLI::App*) { return true; }))
      if (sub->check_name(word)) next = sub;
    if (!next) return word;
    current = next;
  }
  return "";
}

// What `mcvo --version` and `mcvo version` print: the identity every result records.
std::string version_text() {
  const mcvo::BuildInfo& b = mcvo::build_info();
  return "mcvo " + b.source() + "\n" + "commit " + b.commit_full + (b.dirty ? " with uncommitted changes" : "") +
         "\n" + "build " + b.build_type + ", " + b.compiler + ", flags '" + b.cxx_flags + "', baseline ISA " +
         b.baseline_isa + (b.native ? " (-march=native)" : "") + ", assertions " + (b.assertions ? "on" : "off") +
         "\n" + "id " + b.id() + "\n" + "cpu " + mcvo::cpu_model_name() +
         " (the renderer picks its Embree kernels and shading dispatch per run: render.json)";
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any thread starts: SIGINT/SIGTERM remove partial outputs, then exit 130/143.
  mcvo::install_signal_cleanup();
  CLI::App app{
      "mcvo: a testbed for multi-camera direct visual odometry by day and at night.\n"
      "Renders synthetic multi-camera datasets, runs the VO on them (or on real EuRoC/KITTI\n"
      "data) and scores the estimates against ground truth."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  app.set_version_flag("--version", version_text, "Print the binary's identity (commit, dirty flag, build) and exit");
  CLI::App* version = app.add_subcommand("version", "Print the binary's identity (what every result records)");
  static bool version_json = false;
  version->add_flag("--json", version_json, "As the JSON object results carry under \"binary\"");
  version->callback([] {
    if (version_json) std::cout << mcvo::build_info_json().dump(2) << "\n";
    else std::cout << version_text() << "\n";
  });
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (renderer, tracker, end-to-end)");
  bench->require_subcommand(1);

  mcvo::cli::register_scenario_commands(app);
  mcvo::cli::register_render_commands(app, *bench);
  mcvo::cli::register_run_commands(app, *bench);
  mcvo::cli::register_eval_commands(app);
  mcvo::cli::register_experiment_commands(app, *bench);
  mcvo::cli::register_stereo_bench(*bench);
  // A bench group with nothing registered in it would only confuse --help.
  if (bench->get_subcommands([](CLI::App*) { return true; }).empty()) app.remove_subcommand(bench);

  if (const std::string word = unknown_subcommand(app, argc, argv); !word.empty()) {
    std::cerr << "mcvo: error: unknown subcommand '" << word << "' (mcvo --help lists them)\n";
    return mcvo::kExitInputError;
  }
  int code = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    code = app.exit(e) == 0 ? 0 : mcvo::kExitInputError;
  } catch (const mcvo::InputError& e) {
    mcvo::wait_for_signal_cleanup();  // an error caused by the cleanup itself is not the story
    std::cerr << "mcvo: error: " << e.what() << "\n";
    code = mcvo::kExitInputError;
  } catch (const mcvo::cli::ExitCode& e) {
    code = e.code;
  } catch (const std::exception& e) {
    mcvo::wait_for_signal_cleanup();
    std::cerr << "mcvo: internal error: " << e.what() << "\n";
    code = 1;
  }
  mcvo::wait_for_signal_cleanup();
  return code;
}
