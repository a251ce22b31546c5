// The batch tool's subcommands: each registers its options and a function to run.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>

namespace propice::app {

class CommandRegistry {
 public:
  void add(CLI::App* sub, std::function<int()> run) { commands_[sub] = std::move(run); }
  int runSelected() const {
    for (const auto& [sub, run] : commands_) {
      if (sub->parsed()) return run();
    }
    return 2;
  }

 private:
  std::map<CLI::App*, std::function<int()>> commands_;
};

// Adds run, inspect and (when built with render/) render, bench and study.
void registerCommands(CLI::App& cli, CommandRegistry& registry);

}  // namespace propice::app
