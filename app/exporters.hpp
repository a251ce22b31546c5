// The batch tool's VTK exporters: PNG frames (and an mp4 through ffmpeg) rendered off-screen
// through OSMesa, and the .pvd/.vtu particle series. Built only with render/.
#pragma once
#include <memory>
#include <string>

#include "app/snapshot_exporter.hpp"

namespace propice::app {

struct FrameOptions {
  std::string outDir;         // frames go to outDir/frames/frame_NNNNNN.png
  double interval_s = 0;      // simulated time between frames; 0: the scene's or 150 a run
  int width = 0, height = 0;  // 0: the scene's output size
  std::string camera;         // empty: the scene's
  std::string videoPath;      // empty: no video
  double videoFps = 30;
};

// When a video was asked for and ffmpeg is missing, the exporter still writes the PNGs and
// `missingTool()` holds the install hint; the run then ends with exit code 2.
class FrameExporterStatus {
 public:
  virtual ~FrameExporterStatus() = default;
  virtual const std::string& missingTool() const = 0;
};

std::unique_ptr<SnapshotExporter> makeFrameExporter(const FrameOptions& options,
                                                    const FrameExporterStatus** status);
std::unique_ptr<SnapshotExporter> makeVtuExporter(const std::string& outDir, double interval_s);

// `propice render SERIES.pvd --out DIR`: re-renders frames from a saved series.
int renderSeries(const std::string& pvdPath, const FrameOptions& options);

}  // namespace propice::app
