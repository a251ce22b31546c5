// `propice bench`: see bench_command.hpp. Figures are printed one per line as
// "name: value unit" and repeated on a final "bench:" line of key=value pairs that
// bench/compare_lammps.sh and docs/performance.md use.
#include "app/bench_command.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/base/errors.hpp"
#include "core/base/simd_target.hpp"
#include "core/model/model.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/run/cost_estimate.hpp"
#include "core/run/probe_cache.hpp"
#include "core/run/stepping_plan.hpp"
#include "core/scene/scene.hpp"

namespace propice::app {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct BenchArgs {
  std::string problem = "disk";
  std::string scene;
  std::vector<std::string> overrides;
  int threads = 0;
  long steps = 0;
  std::string precision;
  bool lammps = false;
  bool bandwidth = false;
  bool scaling = false;
  std::string workDir = "bench-out";
};

// Where the source tree keeps a file (the build embeds the asset directory).
std::string sourceFile(const std::string& relative) {
  return (fs::path(PROPICE_ASSET_DIR) / ".." / relative).lexically_normal().string();
}

struct Problem {
  std::string scene;
  long steps = 0;
  std::string lammpsInput;     // empty: no LAMMPS equivalent
  bool lammpsExample = false;  // the input is Debian's example (its `run` line is replaced)
};

Problem problemNamed(const std::string& name) {
  if (name == "disk") {
    return {sourceFile("bench/scenes/disk_impact_lammps.toml"), 200,
            sourceFile("bench/lammps/in.disk_impact"), false};
  }
  if (name == "peri_pmb") {
    return {sourceFile("tests/validation/lammps/peri_pmb.toml"), 1000,
            "/usr/share/lammps/examples/peri/in.peri-pmb", true};
  }
  if (name == "milling") return {sourceFile("assets/scenes/milling.toml"), 200, "", false};
  throw InputError("--problem " + name, "expected disk, peri_pmb or milling");
}

long statusBytes(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(key.size())) * 1024L;
  }
  return 0;
}

// Peak RSS since the last resetPeakRss() (Linux VmHWM), else since the process started.
long peakRssBytes() {
  const long hwm = statusBytes("VmHWM");
  if (hwm > 0) return hwm;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

// Linux: writing 5 to clear_refs resets the peak RSS, so that the bandwidth and scaling
// runs do not count against the problem's memory.
void resetPeakRss() {
  std::ofstream("/proc/self/clear_refs") << "5";
}

long currentRssBytes() {
  return statusBytes("VmRSS");
}

// STREAM-like triad a = b + s c over three arrays far larger than the caches; the best of
// ten passes, counting 24 bytes per element as STREAM does.
double triadBandwidth(int threads) {
  const std::size_t n = std::size_t{1} << 25;  // 32 Mi doubles, 256 MiB per array
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0;
    b[i] = 1.0 + static_cast<double>(i % 7);
    c[i] = 2.0;
  }
  double best = 1e300;
  const double s = 3.0;
  for (int pass = 0; pass < 10; ++pass) {
    const auto t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    best = std::min(best, seconds(t0, Clock::now()));
  }
  volatile double sink = a[n / 3];
  (void)sink;
  return 24.0 * static_cast<double>(n) / best;
}

// Set-up time (lattice, bonds, stable step) for cubes of 10k to 1M particles.
void setupScaling() {
  std::printf("set-up scaling (cube, dx = 0.5 mm, m = 3, LAMMPS material):\n");
  std::printf("  %10s %12s %10s %10s %14s\n", "particles", "bonds", "model s", "stencil s",
              "us/particle");
  for (int edge : {22, 47, 100}) {
    const double size = edge * 0.0005;
    std::ostringstream toml;
    toml << "[ice]\nsize = [" << size << ", " << size << ", " << size << "]\n"
         << "dx = 0.0005\nhorizon_factor = 3.0002\ndensity = 2200\n"
         << "micromodulus = 1.6863e22\ncritical_stretch = 0.0005\nalpha = 0.25\n"
         << "partial_volume = \"lammps\"\n[time]\ndt = 1e-7\nsteps = 1\n";
    const auto t0 = Clock::now();
    const auto model = buildModel(parseScene(toml.str(), "scaling.toml"));
    const double t = seconds(t0, Clock::now());
    // The fast kernel's lattice stencil, built at the first force evaluation.
    const auto t1 = Clock::now();
    const bool stencil = usesLatticeStencil(*model);
    const double ts = seconds(t1, Clock::now());
    std::printf("  %10zu %12zu %10.3f %10.3f %14.3f%s\n", model->particleCount(),
                model->bonds.size(), t, ts,
                1e6 * (t + ts) / static_cast<double>(model->particleCount()),
                stencil ? "" : " (no stencil)");
  }
}

// Runs LAMMPS on the same problem; returns seconds per step ("Loop time" / steps), or < 0.
double runLammps(const Problem& p, long steps, int procs, const std::string& workDir,
                 std::string& command) {
  if (std::system("command -v lmp > /dev/null 2>&1") != 0) {
    std::printf("lammps: `lmp` not found (apt-get install -y lammps lammps-examples)\n");
    return -1;
  }
  if (!fs::exists(p.lammpsInput)) {
    std::printf("lammps: input %s not found\n", p.lammpsInput.c_str());
    return -1;
  }
  fs::create_directories(workDir);
  const fs::path input = fs::absolute(fs::path(workDir) / "in.bench");
  {
    std::ifstream in(p.lammpsInput);
    std::ofstream out(input);
    std::string line;
    while (std::getline(in, line)) {
      if (p.lammpsExample && line.rfind("run", 0) == 0) line = "run ${steps}";
      out << line << "\n";
    }
  }
  const bool mpi = procs > 1 && std::system("command -v mpirun > /dev/null 2>&1") == 0;
  std::string launcher = "OMP_NUM_THREADS=1 ";
  if (mpi)
    launcher += "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(procs) + " ";
  command = launcher + "lmp -in " + input.string() + " -var steps " + std::to_string(steps) +
            " -log log.lammps -screen none -nocite";
  const std::string full = "cd '" + fs::absolute(workDir).string() + "' && " + command;
  if (std::system(full.c_str()) != 0) {
    std::printf("lammps: run failed; see %s/log.lammps\n", workDir.c_str());
    return -1;
  }
  std::ifstream log(fs::path(workDir) / "log.lammps");
  std::string line;
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of ", 0) == 0) {
      const double loop = std::stod(line.substr(13));
      return loop / static_cast<double>(steps);
    }
  }
  return -1;
}

int runBench(const BenchArgs& args) {
  if (args.threads > 0) omp_set_num_threads(args.threads);
  const int threads = omp_get_max_threads();
  std::printf("threads: %d\n", threads);
  std::ostringstream summary;
  summary << "bench: threads=" << threads;

  if (args.bandwidth) {
    const double bw = triadBandwidth(threads);
    std::printf("memory bandwidth (triad, %d threads): %.2f GB/s\n", threads, bw * 1e-9);
    summary << " triad_GBps=" << bw * 1e-9;
  }
  if (args.scaling) setupScaling();

  Problem problem = problemNamed(args.problem);
  if (!args.scene.empty()) problem = {args.scene, 0, "", false};
  std::vector<std::string> overrides = args.overrides;
  if (!args.precision.empty()) overrides.push_back("precision=" + args.precision);
  const Scene scene = loadScene(problem.scene, overrides);
  // Before the RSS baseline: the probe's blocks are not the problem's memory.
  const ProbeFigures probe = cachedProbe(probeKeyOf(scene), defaultProbeCacheOptions());
  resetPeakRss();
  const long rssBefore = currentRssBytes();
  const auto tSetup = Clock::now();
  const auto model = buildModel(scene);
  State state = makeInitialState(*model);
  const double setup = seconds(tSetup, Clock::now());
  const long steps = args.steps > 0 ? args.steps : (problem.steps > 0 ? problem.steps : 100);
  const std::size_t n = model->particleCount();
  const double bonds = static_cast<double>(model->bonds.size());

  const auto t0 = Clock::now();
  for (long s = 0; s < steps; ++s) step(*model, state);
  const double wall = seconds(t0, Clock::now());
  const double perStep = wall / static_cast<double>(steps);
  const long peak = peakRssBytes();

  // The force kernels alone, on the final (damaged) state; the reference kernel updates the
  // same bond flags, so it runs on a copy.
  auto timeKernel = [&](auto&& kernel, int repeats) {
    State copy = state;
    kernel(copy);  // warm-up: builds scratch
    const auto k0 = Clock::now();
    for (int r = 0; r < repeats; ++r) kernel(copy);
    return seconds(k0, Clock::now()) / repeats;
  };
  const int repeats = n > 50000 ? 20 : 100;
  const double fast =
      timeKernel([&](State& s) { computeForcesFast(*model, s, model->scene.precision); }, repeats);
  // The same kernel with the passes of every instruction set this CPU runs, in one run, so
  // that their ratios are measured on the same state and the same machine load.
  std::ostringstream byTarget;
  double generic = fast;
  for (SimdTarget target : runnableSimdTargets()) {
    const double t = timeKernel(
        [&](State& s) { computeForcesFast(*model, s, model->scene.precision, target); }, repeats);
    if (target == SimdTarget::Scalar) generic = t;
    byTarget << (byTarget.tellp() > 0 ? ", " : "") << simdTargetName(target) << " " << std::fixed
             << std::setprecision(3) << 1e3 * t << " ms";
    summary << " kernel_ms_" << simdTargetName(target) << "=" << 1e3 * t;
  }
  const bool stencil = usesLatticeStencil(*model);
  const double rows = stencil ? timeKernel(
                                    [&](State& s) {
                                      computeForcesFast(*model, s, model->scene.precision,
                                                        model->simd, BondLayout::Rows);
                                    },
                                    repeats)
                              : fast;
  const double reference =
      timeKernel([&](State& s) { computeForcesReference(*model, s); }, std::max(5, repeats / 4));

  double damage = 0;
  for (std::size_t i = 0; i < n; ++i) damage += state.damage(*model, i);
  std::printf("problem: %s (%s), precision %s\n",
              args.scene.empty() ? args.problem.c_str() : "scene", problem.scene.c_str(),
              model->scene.precision == Precision::Float ? "float" : "double");
  std::printf("particles: %zu, bonds: %.0f (%.1f per particle, both directions)\n", n, bonds,
              2 * bonds / static_cast<double>(n));
  std::printf("set-up: %.3f s\n", setup);
  std::printf("steps: %ld, wall: %.3f s, per step: %.3f ms\n", steps, wall, 1e3 * perStep);
  std::printf("bond updates/s (whole step): %.3e\n", bonds / perStep);
  std::printf(
      "force kernel per call: fast %.3f ms (%.3e bonds/s), reference %.3f ms (%.3e "
      "bonds/s), speed-up %.2fx\n",
      1e3 * fast, bonds / fast, 1e3 * reference, bonds / reference, reference / fast);
  std::printf("bond loop: %s, %s; the generic pass %.3f ms per call (%.2fx the time)\n",
              stencil ? "lattice stencil" : "partner-list rows", simdTargetName(model->simd),
              1e3 * generic, generic / fast);
  std::printf("force kernel per call by instruction set: %s\n", byTarget.str().c_str());
  if (stencil) {
    std::printf("partner-list rows on the same state: %.3f ms per call (%.2fx the stencil's)\n",
                1e3 * rows, rows / fast);
  }
  // The estimate a run of these steps would show (its step timed on the model, as `propice
  // run` times it), against what they took: the benchmark of the cost estimate
  // (docs/performance.md, "The cost estimate"). After the peak RSS: the timing's scratch state
  // is no part of the problem's memory.
  RunSize size = timedRunSizeOf(*model, probe, threads);
  size.steps = static_cast<double>(steps);
  const CostEstimate estimate = estimateCost(probe, size, stencil, threads);
  std::printf("cost estimate (machine probe%s): %.3f ms per step; measured / estimated %.2f\n",
              probe.fromCache ? ", cached" : "", 1e3 * estimate.step_s, perStep / estimate.step_s);
  std::printf(
      "peak RSS: %.1f MB, %.0f bytes/particle (%.0f bytes/particle above the %.1f MB "
      "before set-up)\n",
      peak * 1e-6, static_cast<double>(peak) / n, static_cast<double>(peak - rssBefore) / n,
      rssBefore * 1e-6);
  std::printf("mean damage after %ld steps: %.4f, broken bonds: %zu\n", steps, damage / n,
              state.brokenBonds);
  summary << " problem=" << (args.scene.empty() ? args.problem : "scene") << " particles=" << n
          << " bonds=" << static_cast<long>(bonds) << " steps=" << steps
          << " ms_per_step=" << 1e3 * perStep << " bond_updates_per_s=" << bonds / perStep
          << " kernel_ms=" << 1e3 * fast << " generic_kernel_ms=" << 1e3 * generic
          << " rows_kernel_ms=" << 1e3 * rows << " reference_kernel_ms=" << 1e3 * reference
          << " bytes_per_particle=" << static_cast<double>(peak) / n
          << " estimated_ms_per_step=" << 1e3 * estimate.step_s
          << " measured_over_estimate=" << perStep / estimate.step_s;

  if (args.lammps) {
    if (problem.lammpsInput.empty()) {
      std::printf("lammps: no LAMMPS equivalent of this problem\n");
    } else {
      std::string command;
      const double lmp = runLammps(problem, steps, threads, args.workDir, command);
      if (lmp > 0) {
        std::printf("lammps: %s\n", command.c_str());
        std::printf("lammps per step: %.3f ms; propice per step: %.3f ms; ratio %.1fx\n", 1e3 * lmp,
                    1e3 * perStep, lmp / perStep);
        summary << " lammps_ms_per_step=" << 1e3 * lmp << " ratio=" << lmp / perStep;
      }
    }
  }
  std::printf("%s\n", summary.str().c_str());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& cli, CommandRegistry& registry) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = cli.add_subcommand(
      "bench", "time a PMB problem: wall time per step, bond updates/s, bytes/particle");
  sub->add_option("--problem", args->problem,
                  "disk (Silling-Askari, 103k particles), peri_pmb "
                  "(LAMMPS example) or milling")
      ->check(CLI::IsMember({"disk", "peri_pmb", "milling"}))
      ->capture_default_str();
  sub->add_option("--scene", args->scene, "time this scene file instead of a named problem");
  sub->add_option("--set", args->overrides, "override a scene key (repeatable)");
  sub->add_option("--threads", args->threads, "OpenMP threads (and LAMMPS MPI ranks)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--steps", args->steps, "steps to time (default: the problem's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--precision", args->precision, "double or float (default: the scene's)")
      ->check(CLI::IsMember({"double", "float"}));
  sub->add_flag("--lammps", args->lammps,
                "also run the problem in LAMMPS (mpirun -np THREADS lmp) and print the ratio");
  sub->add_flag("--bandwidth", args->bandwidth, "measure memory bandwidth (STREAM-like triad)");
  sub->add_flag("--scaling", args->scaling, "time set-up for 10k, 100k and 1M particles");
  sub->add_option("--work-dir", args->workDir, "where LAMMPS runs")->capture_default_str();
  registry.add(sub, [args] { return runBench(*args); });
}

}  // namespace propice::app
