// PNG/mp4 frames and VTU series as output-stage plug-ins of the batch run.
#include "app/exporters.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/base/errors.hpp"
#include "render/frame_writer.hpp"
#include "render/offscreen_context.hpp"
#include "render/scene_view.hpp"
#include "render/video_pipe.hpp"
#include "render/vtu_series.hpp"

namespace propice::app {

namespace {

// Renders snapshots of one model to numbered PNGs and, when possible, an mp4.
class FrameExporter final : public SnapshotExporter, public FrameExporterStatus {
 public:
  explicit FrameExporter(FrameOptions options) : options_(std::move(options)) {}

  std::string name() const override { return "frames"; }
  double interval() const override { return interval_; }
  const std::string& missingTool() const override { return missingTool_; }

  void begin(const Model& model) override {
    const OutputSpec& out = model.scene.output;
    interval_ = options_.interval_s > 0 ? options_.interval_s
                : out.frameInterval > 0
                    ? out.frameInterval
                    : model.time.dt * static_cast<double>(model.time.steps) / 150;
    ViewOptions view;
    view.width = options_.width > 0 ? options_.width : out.width;
    view.height = options_.height > 0 ? options_.height : out.height;
    view.camera = options_.camera.empty() ? out.camera : options_.camera;
    view.cullHidden = out.renderCulling;
    view.title = model.scene.name;
    view.chartDuration_s = model.time.dt * static_cast<double>(model.time.steps);
    std::vector<PanelMesh> meshes;
    for (const RigidBody& b : model.bodies) meshes.push_back(b.mesh);
    begin(std::move(meshes), view);
    if (!model.bodies.empty()) overlay_.rotationRate_rps = model.bodies[0].spec.rotationRate;
    overlay_.iceSpeed_mps = model.scene.boundary.feedVelocity.norm();
  }

  void begin(std::vector<PanelMesh> meshes, const ViewOptions& view) {
    frameDir_ = (std::filesystem::path(options_.outDir) / "frames").string();
    std::filesystem::create_directories(frameDir_);
    context_ = std::make_unique<OffscreenContext>(view.width, view.height);
    view_ = std::make_unique<SceneView>(std::move(meshes), view);
    if (!options_.videoPath.empty()) {
      const ToolCheck ffmpeg = checkFfmpeg();
      if (ffmpeg.available) {
        video_.open(options_.videoPath, view.width, view.height, options_.videoFps);
      } else {
        missingTool_ = ffmpeg.message;
        std::fprintf(stderr, "propice: cannot make %s: %s\n  PNG frames are still written to %s\n",
                     options_.videoPath.c_str(), ffmpeg.message.c_str(), frameDir_.c_str());
      }
    }
  }

  void write(const Snapshot& snapshot) override { writeFrame(snapshot, overlay_); }
  double timeOneOutput(const Snapshot& snapshot) override {
    // The first render builds VTK's pipelines and compiles the shaders; of the three after
    // it the median, since one frame on a shared machine can be preempted.
    const std::string path = (std::filesystem::path(frameDir_) / ".frame-cost.png").string();
    std::vector<double> seconds;
    for (int k = 0; k < 4; ++k) {
      const auto start = std::chrono::steady_clock::now();
      view_->update(snapshot, overlay_);
      view_->render(*context_);
      writer_.write(view_->renderWindow(), path);
      if (k > 0) {
        seconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
    }
    std::sort(seconds.begin(), seconds.end());
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return seconds[1];
  }
  nlohmann::json progress() const override { return {{"frames", count_}}; }
  void resume(const nlohmann::json& progress) override {
    count_ = progress.value("frames", std::size_t{0});
  }

  void writeFrame(const Snapshot& snapshot, const OverlayText& overlay) {
    view_->update(snapshot, overlay);
    view_->render(*context_);
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu.png", count_++);
    const Image image =
        writer_.write(view_->renderWindow(), (std::filesystem::path(frameDir_) / name).string());
    if (video_.isOpen()) video_.write(image);
  }

  void end(bool complete) override {
    if (video_.isOpen()) video_.close();
    std::fprintf(stderr, "%zu frames%s in %s%s%s\n", count_, complete ? "" : " (run interrupted)",
                 frameDir_.c_str(), video_.framesWritten() > 0 ? "; video " : "",
                 video_.framesWritten() > 0 ? options_.videoPath.c_str() : "");
  }

  OverlayText overlay_;

 private:
  FrameOptions options_;
  double interval_ = 0;
  std::string frameDir_;
  std::string missingTool_;
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<SceneView> view_;
  FrameWriter writer_;
  VideoPipe video_;
  std::size_t count_ = 0;
};

class VtuExporter final : public SnapshotExporter {
 public:
  VtuExporter(std::string outDir, double interval)
      : outDir_(std::move(outDir)), interval_(interval) {}
  std::string name() const override { return "vtu"; }
  double interval() const override { return interval_; }
  void begin(const Model& model) override {
    if (interval_ <= 0) {
      interval_ = model.scene.output.vtuInterval > 0
                      ? model.scene.output.vtuInterval
                      : model.time.dt * static_cast<double>(model.time.steps) / 20;
    }
    std::vector<PanelMesh> meshes;
    for (const RigidBody& b : model.bodies) meshes.push_back(b.mesh);
    writer_ = std::make_unique<VtuSeriesWriter>(outDir_, "particles", std::move(meshes));
  }
  void write(const Snapshot& snapshot) override { writer_->write(snapshot); }
  nlohmann::json progress() const override {
    const VtuSeriesWriter::Progress p = writer_->progress();
    return {{"times_s", p.times}, {"load_samples", p.loadSamples}};
  }
  void resume(const nlohmann::json& progress) override {
    VtuSeriesWriter::Progress p;
    p.times = progress.value("times_s", std::vector<double>{});
    p.loadSamples = progress.value("load_samples", std::size_t{0});
    writer_->continueFrom(p);
  }
  void end(bool) override {
    std::fprintf(stderr, "%zu .vtu files, series %s\n", writer_->filesWritten(),
                 writer_->pvdPath().c_str());
  }

 private:
  std::string outDir_;
  double interval_;
  std::unique_ptr<VtuSeriesWriter> writer_;
};

}  // namespace

std::unique_ptr<SnapshotExporter> makeFrameExporter(const FrameOptions& options,
                                                    const FrameExporterStatus** status) {
  auto e = std::make_unique<FrameExporter>(options);
  if (status) *status = e.get();
  return e;
}

std::unique_ptr<SnapshotExporter> makeVtuExporter(const std::string& outDir, double interval_s) {
  return std::make_unique<VtuExporter>(outDir, interval_s);
}

int renderSeries(const std::string& pvdPath, const FrameOptions& options) {
  if (!std::filesystem::exists(pvdPath)) throw InputError(pvdPath, "no such series file");
  VtuSeriesReader reader(pvdPath);
  if (reader.size() == 0) throw InputError(pvdPath, "the series lists no .vtu files");
  FrameExporter exporter(options);
  ViewOptions view;
  view.width = options.width > 0 ? options.width : 1280;
  view.height = options.height > 0 ? options.height : 720;
  view.camera = options.camera.empty() ? "iso" : options.camera;
  view.title = std::filesystem::path(pvdPath).stem().string();
  view.chartDuration_s = reader.time(reader.size() - 1);
  exporter.begin(reader.bodies(), view);
  for (std::size_t i = 0; i < reader.size(); ++i) exporter.writeFrame(reader.read(i), {});
  exporter.end(true);
  return exporter.missingTool().empty() ? 0 : kExitBadInput;
}

}  // namespace propice::app
