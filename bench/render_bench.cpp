// render_bench: frames per second of SceneView + FrameWriter on the demo scene through OSMesa.
// usage: render_bench [--particles N] [--frames F] [--size WxH] [--camera NAME] [--out DIR]
//                     [--flat] (no sphere impostors) [--clip] [--hide-intact]
//                     [--png-level 0..9] [--damage-all] (every particle damaged: nothing can be
//                     culled) [--no-cull] (send every particle: the scene's output.render_culling
//                     = false, the peer that culling is measured against)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "render/demo_scene.hpp"
#include "render/frame_writer.hpp"
#include "render/offscreen_context.hpp"
#include "render/scene_view.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  std::size_t particles = 100000;
  int frames = 20, width = 1280, height = 720, pngLevel = 1;
  std::string camera = "iso", out = "/tmp/propice_render_bench";
  bool flat = false, clip = false, hideIntact = false, damageAll = false, noCull = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--particles") {
      particles = std::stoul(next());
    } else if (a == "--frames") {
      frames = std::stoi(next());
    } else if (a == "--size") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%dx%d", &width, &height) != 2) {
        std::fprintf(stderr, "--size wants WxH, got %s\n", v.c_str());
        return 2;
      }
    } else if (a == "--camera") {
      camera = next();
    } else if (a == "--out") {
      out = next();
    } else if (a == "--clip") {
      clip = true;
    } else if (a == "--hide-intact") {
      hideIntact = true;
    } else if (a == "--damage-all") {
      damageAll = true;
    } else if (a == "--no-cull") {
      noCull = true;
    } else if (a == "--png-level") {
      pngLevel = std::stoi(next());
    } else if (a == "--flat") {
      flat = true;
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  unsetenv("DISPLAY");
  std::filesystem::create_directories(out);

  propice::DemoScene demo = propice::makeDemoScene(particles);
  // Worst case for culling: every particle damaged, so every one is sent to VTK.
  if (damageAll)
    for (float& d : demo.snapshot.damage) d = std::max(d, 0.5f);
  propice::OffscreenContext context(width, height);
  propice::ViewOptions options;
  options.width = width;
  options.height = height;
  options.camera = camera;
  options.title = "render_bench: demo milling frame";
  options.pointsAsSpheres = !flat;
  options.clipPlane = clip;
  options.hideIntact = hideIntact;
  options.cullHidden = !noCull;
  options.chartDuration_s = 0.03;
  propice::SceneView view({demo.propeller}, options);
  propice::FrameWriter writer(pngLevel);
  propice::OverlayText overlay{15, 1.0, "bench"};

  double updateMs = 0, renderMs = 0, writeMs = 0;
  const auto start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    // The propeller turns, the loads and the clock advance; the ice stays (render cost only).
    const double angle = 0.4 + 0.05 * f;
    demo.snapshot.bodyPoses[0].rotation =
        Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
    demo.snapshot.time_s = angle / (2 * 3.14159265358979 * 15);
    demo.snapshot.step += 100;
    while (demo.snapshot.loadHistory.back().time_s + 1e-4 <= demo.snapshot.time_s)
      demo.snapshot.loadHistory.push_back(
          propice::demoLoadSample(demo.snapshot.loadHistory.back().time_s + 1e-4));
    auto t0 = Clock::now();
    view.update(demo.snapshot, overlay);
    updateMs += msSince(t0);
    t0 = Clock::now();
    view.render(context);
    renderMs += msSince(t0);
    t0 = Clock::now();
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%05d.png", f);
    writer.write(view.renderWindow(), out + name);
    writeMs += msSince(t0);
  }
  const double totalMs = msSince(start);
  std::printf("renderer: %s\n", propice::OffscreenContext::rendererName());
  std::printf("%dx%d, %zu particles (%zu sent to VTK), %d frames, camera %s, %s\n", width, height,
              demo.snapshot.particleCount(), view.visibleParticleCount(), frames, camera.c_str(),
              flat ? "flat points" : "sphere impostors");
  std::printf("per frame: update %.1f ms, render %.1f ms, readback+PNG %.1f ms, total %.1f ms\n",
              updateMs / frames, renderMs / frames, writeMs / frames, totalMs / frames);
  std::printf("%.2f frames/s (frames in %s)\n", 1000.0 * frames / totalMs, out.c_str());
  return 0;
}
