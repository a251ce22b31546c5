// Subcommand options and their wiring to core/ and the exporters.
#include "app/commands.hpp"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/bench_command.hpp"
#include "app/run_command.hpp"
#include "app/signals.hpp"
#include "app/windows_command.hpp"
#include "core/base/errors.hpp"
#include "core/run/probe_cache.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/run_summary.hpp"
#include "core/run/stepping_plan.hpp"
#ifdef PROPICE_WITH_RENDER
#include "app/exporters.hpp"
#include "app/study_command.hpp"
#endif
#include "core/scene/scene.hpp"

namespace propice::app {

namespace {

struct RunArgs {
  RunOptions run;
  bool frames = false;
  bool vtu = false;
  double frameEvery = 0;
  std::string size;
  std::string camera;
  std::string video;
  bool force = false;
};

#ifdef PROPICE_WITH_RENDER
// "1280x720" -> width, height; throws InputError naming the option.
void parseSize(const std::string& text, int& width, int& height) {
  if (text.empty()) return;
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw InputError("--size " + text, "expected WIDTHxHEIGHT, each 16 .. 8192, e.g. 1280x720");
  }
  width = w;
  height = h;
}
#endif

void addSceneOptions(CLI::App* sub, std::string& scene, std::vector<std::string>& overrides) {
  sub->add_option("scene", scene, "scene file (TOML), e.g. assets/scenes/milling.toml")->required();
  sub->add_option("--set", overrides, "override a scene key: --set ice.dx=0.004 (repeatable)");
}

// What `propice resume` needs to run the outputs as `propice run` did, kept in the checkpoint.
nlohmann::json resumeOptionsOf(const RunArgs& a) {
  return {{"quiet", a.run.quiet}, {"frames", a.frames},
          {"vtu", a.vtu},         {"frame_every_s", a.frameEvery},
          {"size", a.size},       {"camera", a.camera},
          {"video", a.video},     {"checkpoint_every_s", a.run.checkpointEvery_s}};
}

RunArgs runArgsOf(const nlohmann::json& j) {
  RunArgs a;
  a.run.quiet = j.value("quiet", false);
  a.frames = j.value("frames", false);
  a.vtu = j.value("vtu", false);
  a.frameEvery = j.value("frame_every_s", 0.0);
  a.size = j.value("size", std::string());
  a.camera = j.value("camera", std::string());
  a.video = j.value("video", std::string());
  a.run.checkpointEvery_s = j.value("checkpoint_every_s", 0.0);
  return a;
}

// The exporters the arguments ask for, then the run (from t = 0 or from `resume`, whose
// exporters go on where they were).
int runWithOutputs(const std::shared_ptr<const Model>& model, const RunArgs& args,
                   Checkpoint* resume) {
  std::vector<std::unique_ptr<SnapshotExporter>> exporters;
  const bool frames = args.frames || !args.video.empty();
  const bool vtu = args.vtu || model->scene.output.vtu;
  std::string video = args.video;
  if (resume && !video.empty()) {
    // An mp4 cannot be appended to; the frames go on.
    std::fprintf(stderr, "propice: note: the resumed run does not add to %s; encode it from %s\n",
                 video.c_str(), (std::filesystem::path(args.run.outDir) / "frames").c_str());
    video.clear();
  }
#ifdef PROPICE_WITH_RENDER
  const FrameExporterStatus* frameStatus = nullptr;
  if (frames) {
    FrameOptions fo;
    fo.outDir = args.run.outDir;
    fo.interval_s = args.frameEvery;
    parseSize(args.size, fo.width, fo.height);
    fo.videoPath = video;
    exporters.push_back(makeFrameExporter(fo, &frameStatus));
  }
  if (vtu) {
    exporters.push_back(
        makeVtuExporter((std::filesystem::path(args.run.outDir) / "vtu").string(), 0));
  }
#else
  if (frames || args.vtu) {
    throw InputError("--frames/--video/--vtu", "this propice was built without render/ (VTK)");
  }
#endif
  const int code = runModel(model, args.run, exporters, nullptr, resume);
#ifdef PROPICE_WITH_RENDER
  if (code == 0 && frameStatus && !frameStatus->missingTool().empty()) {
    std::fprintf(stderr, "propice: error: --video %s: %s (the PNG frames are kept)\n",
                 args.video.c_str(), frameStatus->missingTool().c_str());
    return kExitBadInput;
  }
#endif
  return code;
}

}  // namespace

void registerCommands(CLI::App& cli, CommandRegistry& registry) {
  auto runArgs = std::make_shared<RunArgs>();
  CLI::App* run = cli.add_subcommand("run", "run a scene; writes loads.csv and summary.json");
  addSceneOptions(run, runArgs->run.scenePath, runArgs->run.overrides);
  run->add_option("--out", runArgs->run.outDir, "output directory")->capture_default_str();
  run->add_flag("--quiet", runArgs->run.quiet, "no estimate or progress line");
  run->add_flag("--frames", runArgs->frames, "render PNG frames to OUT/frames (off-screen)");
  run->add_option("--frame-every", runArgs->frameEvery, "simulated seconds between frames")
      ->check(CLI::PositiveNumber);
  run->add_option("--size", runArgs->size, "frame size WIDTHxHEIGHT (default: the scene's)");
  run->add_option("--camera", runArgs->camera, "camera preset: iso, side, shaft, cut")
      ->check(CLI::IsMember({"iso", "side", "shaft", "cut"}));
  run->add_option("--video", runArgs->video, "also encode the frames to an mp4 (needs ffmpeg)");
  run->add_flag("--vtu", runArgs->vtu, "write a .pvd series of .vtu particle files to OUT/vtu");
  run->add_flag("--force", runArgs->force,
                "run even if the memory or time estimate says the run cannot fit or is too long");
  run->add_option("--checkpoint-every", runArgs->run.checkpointEvery_s,
                  "wall seconds between checkpoints in OUT/checkpoint (propice resume OUT)")
      ->check(CLI::PositiveNumber);
  registry.add(run, [runArgs] {
    std::vector<std::string> overrides = runArgs->run.overrides;
    if (!runArgs->camera.empty()) overrides.push_back("output.camera=" + runArgs->camera);
    const Scene scene = loadScene(runArgs->run.scenePath, overrides);
    RunArgs args = *runArgs;
    // Before anything large is allocated, and before the machine probe (which may take a
    // second): a scene that cannot fit is refused in a moment.
    refuseWhatCannotFit(scene, estimateRun(scene, requestedThreads(args.run.threads)),
                        availableMemoryBytes(), runArgs->force);
    args.run.probe = cachedProbe(probeKeyOf(scene), defaultProbeCacheOptions());
    const RunEstimate estimate =
        estimateRun(scene, requestedThreads(args.run.threads), &args.run.probe);
    refuseUnfitRun(scene, estimate, availableMemoryBytes(), runArgs->force);
    // The layout the probe finds faster for this size; runModel then picks the threads.
    const auto model = buildModel(scene, estimate.layout);
    installStopHandler();
    args.run.resumeOptions = resumeOptionsOf(args);
    return runWithOutputs(model, args, nullptr);
  });

  auto resumeDir = std::make_shared<std::string>();
  CLI::App* resume = cli.add_subcommand(
      "resume", "continue a stopped or killed run from its checkpoint (OUT/checkpoint)");
  resume->add_option("out", *resumeDir, "the run's output directory (its --out)")->required();
  registry.add(resume, [resumeDir] {
    Checkpoint checkpoint = readCheckpoint(checkpointPath(*resumeDir));
    installStopHandler();
    RunArgs args = runArgsOf(checkpoint.run.options);
    args.run.outDir = *resumeDir;
    // The same thread count sums the forces in the same order: the run continues bit for
    // bit. --threads (or OMP_NUM_THREADS) chooses another.
    const char* env = std::getenv("OMP_NUM_THREADS");
    args.run.threads = env && *env ? 0 : checkpoint.run.threads;
    args.run.resumeOptions = checkpoint.run.options;
    args.run.probe = cachedProbe(probeKeyOf(checkpoint.model->scene), defaultProbeCacheOptions());
    if (!args.run.quiet) {
      std::fprintf(stderr, "resuming %s at step %llu, t = %.6g s\n", resumeDir->c_str(),
                   static_cast<unsigned long long>(checkpoint.state.step), checkpoint.state.time);
    }
    return runWithOutputs(checkpoint.model, args, &checkpoint);
  });

#ifdef PROPICE_WITH_RENDER
  auto renderArgs = std::make_shared<RunArgs>();
  CLI::App* render = cli.add_subcommand("render", "re-render PNG frames from a saved .pvd series");
  render->add_option("series", renderArgs->run.scenePath, "a .pvd file written by run --vtu")
      ->required();
  render->add_option("--out", renderArgs->run.outDir, "output directory")->capture_default_str();
  render->add_option("--size", renderArgs->size, "frame size WIDTHxHEIGHT");
  render->add_option("--camera", renderArgs->camera, "camera preset: iso, side, shaft, cut")
      ->check(CLI::IsMember({"iso", "side", "shaft", "cut"}));
  render->add_option("--video", renderArgs->video, "also encode an mp4 (needs ffmpeg)");
  registry.add(render, [renderArgs] {
    FrameOptions fo;
    fo.outDir = renderArgs->run.outDir;
    fo.camera = renderArgs->camera;
    fo.videoPath = renderArgs->video;
    parseSize(renderArgs->size, fo.width, fo.height);
    return renderSeries(renderArgs->run.scenePath, fo);
  });
#endif

  auto inspectScene = std::make_shared<std::string>();
  auto inspectOverrides = std::make_shared<std::vector<std::string>>();
  CLI::App* inspect =
      cli.add_subcommand("inspect", "the model's figures as JSON, without stepping");
  addSceneOptions(inspect, *inspectScene, *inspectOverrides);
  registry.add(inspect, [inspectScene, inspectOverrides] {
    const Scene scene = loadScene(*inspectScene, *inspectOverrides);
    const double available = availableMemoryBytes();
    // The model cannot be built here: show the estimate alone, then the refusal.
    const auto refuseShowing = [&](const RunEstimate& estimate, bool memoryOnly) {
      try {
        if (memoryOnly) {
          refuseWhatCannotFit(scene, estimate, available, false);
        } else {
          refuseUnfitRun(scene, estimate, available, false);
        }
      } catch (const InputError&) {
        std::cout << runEstimateJson(estimate, available).dump(2) << "\n";
        throw;
      }
    };
    // Before the machine probe, as `propice run` does: a probe on a loaded machine is not
    // cached and may take a second, and a scene that cannot fit is refused at once.
    refuseShowing(estimateRun(scene, requestedThreads(0)), true);
    const ProbeFigures probe = cachedProbe(probeKeyOf(scene), defaultProbeCacheOptions());
    const RunEstimate estimate = estimateRun(scene, requestedThreads(0), &probe);
    const nlohmann::json estimateJson = runEstimateJson(estimate, available);
    refuseShowing(estimate, false);
    const auto model = buildModel(scene, estimate.layout);
    // As `propice run` without outputs would step it: the model's layout, the threads the
    // probe finds faster for its size.
    const SteppingPlan plan =
        planStepping(probe, timedRunSizeOf(*model, probe, requestedThreads(0)), requestedThreads(0),
                     {}, model->bondLayout);
    nlohmann::json figures = modelFigures(*model, plan.threads, steppingJson(plan, probe));
    figures.update(estimateJson);
    // The built model's estimate (contact included), not the scene-only one.
    figures["estimated_wall_time_s"] = plan.cost.expectedWallTime;
    figures["estimate_threads"] = plan.threads;
    std::cout << figures.dump(2) << "\n";
    return 0;
  });
#ifdef PROPICE_WITH_RENDER
  addStudyCommands(cli, registry);
#endif
  // `propice bench`: app/bench_command.cpp.
  addBenchCommand(cli, registry);
  addWindowsCommand(cli, registry);
}

}  // namespace propice::app
