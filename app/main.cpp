// propice: the batch tool. Subcommands: run, inspect (and render, bench, study when built).
// Every user-facing error is printed here, once, with exit code 2.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include "app/commands.hpp"
#include "core/base/errors.hpp"
#include "core/base/simd_target.hpp"
#include "core/run/stepping_plan.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"propice: a rigid propeller milling peridynamic ice"};
  cli.require_subcommand(1);
  // Options a subcommand does not know fall through to here, so `--threads N` works before
  // the subcommand and after it, as README.md writes it (`propice run SCENE --threads 2`).
  cli.fallthrough();
  int threads = 0;
  cli.add_option("--threads", threads,
                 "OpenMP threads, kept as given (default: the machine probe's choice for the "
                 "model, one fewer for each core other processes keep busy)")
      ->check(CLI::Range(1, 1024));
  std::string simd;
  cli.add_option("--simd", simd,
                 "instruction set of the bond passes: best, scalar, sse4, avx2, avx512, neon, sve, "
                 "sve2 (default: the scene's simd key, else best; PROPICE_SIMD does the same)")
      ->check(CLI::IsMember(propice::simdTargetNames()));
  std::string layout;
  cli.add_option("--layout", layout,
                 "bond layout: best (the probe's choice), stencil, rows (default: best; "
                 "PROPICE_LAYOUT does the same); with --threads it gives the same bits run "
                 "after run")
      ->check(CLI::IsMember({"best", "stencil", "rows"}));
  bool noProbeCache = false;
  cli.add_flag("--no-probe-cache", noProbeCache,
               "time this machine again instead of reading the cached probe "
               "(PROPICE_NO_PROBE_CACHE=1 does the same)");
  propice::app::CommandRegistry registry;
  propice::app::registerCommands(cli, registry);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : propice::kExitBadInput;
  }
  if (threads > 0) {
    omp_set_num_threads(threads);  // this thread's kernels (bench)
    // and the simulation worker's thread, which reads the request from here
    setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  }
  // The model reads it when it is built, in whichever thread builds it.
  if (!simd.empty()) setenv(propice::kSimdEnvironmentVariable, simd.c_str(), 1);
  // Read where the run's layout is planned (core/run/stepping_plan.hpp).
  if (!layout.empty()) setenv(propice::kLayoutEnvironmentVariable, layout.c_str(), 1);
  // Read where the probe's cache options are made (core/run/probe_cache.hpp).
  if (noProbeCache) setenv("PROPICE_NO_PROBE_CACHE", "1", 1);
  try {
    return registry.runSelected();
  } catch (const propice::InputError& e) {
    std::fprintf(stderr, "propice: error: %s\n", e.what());
    return propice::kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "propice: error: %s\n", e.what());
    return propice::kExitBadInput;
  } catch (const std::bad_alloc&) {
    // Only with --force past the memory estimate: say so instead of aborting.
    std::fprintf(stderr,
                 "propice: error: out of memory; the scene needs more than this machine has "
                 "(see `propice inspect SCENE`, memory_estimate_bytes); increase ice.dx\n");
    return propice::kExitBadInput;
  }
}
