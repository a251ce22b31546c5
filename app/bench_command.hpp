// `propice bench`: wall time per step, bond updates per second and memory per particle on a
// fixed problem, optionally side by side with LAMMPS; also the machine's memory bandwidth
// (a STREAM-like triad) and the O(N) scaling of model set-up. docs/performance.md.
#pragma once
#include <CLI/CLI.hpp>

#include "app/commands.hpp"

namespace propice::app {

void addBenchCommand(CLI::App& cli, CommandRegistry& registry);

}  // namespace propice::app
