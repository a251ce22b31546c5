// `propice study convergence|stability`: sweeps of runs (core/study, core/stability) with
// their CSV tables and charts (render/charts). Built only with render/.
#pragma once
#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace propice::app {

// Adds `study` with its `convergence` and `stability` subcommands.
void addStudyCommands(CLI::App& cli, CommandRegistry& registry);

}  // namespace propice::app
