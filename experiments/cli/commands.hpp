#pragma once
// Each module's subcommands register themselves on the `mcvo` app here.
// Callbacks throw mcvo::InputError for user mistakes; main() prints it and exits 2.
#include <CLI/CLI.hpp>

namespace mcvo::cli {

// Thrown by a callback that has reported its outcome and wants main() to exit with `code`
// (e.g. `mcvo run` when no frame was tracked, kExitNoPose).
struct ExitCode {
  int code;
};

// `mcvo run`: the run was written, but the VO estimated no pose (every frame lost).
inline constexpr int kExitNoPose = 3;

// `mcvo scenario check|keys` (sim)
void register_scenario_commands(CLI::App& app);
// `mcvo render`, `mcvo bench render` (renderer)
void register_render_commands(CLI::App& app, CLI::App& bench);
// `mcvo run`, `mcvo bench track` (vo)
void register_run_commands(CLI::App& app, CLI::App& bench);
// `mcvo bench window` (vo/mapping: native vs Ceres window solver; window_bench_cmd.cpp)
void register_window_bench(CLI::App& bench);
// `mcvo bench stereo` (vo/mapping: plane-sweep depth initialisation on real frames; stereo_bench_cmd.cpp)
void register_stereo_bench(CLI::App& bench);
// `mcvo eval`, `mcvo gmm` (harness)
void register_eval_commands(CLI::App& app);
// `mcvo demo`, `mcvo sweep`, `mcvo bench e2e` (experiments)
void register_experiment_commands(CLI::App& app, CLI::App& bench);

}  // namespace mcvo::cli
