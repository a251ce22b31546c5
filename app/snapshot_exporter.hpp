// SnapshotExporter: an output stage plug-in fed with the run's snapshots on the main thread
// (PNG frames, video, VTU series). The batch run owns the stream; exporters only write.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/model/model.hpp"
#include "core/run/snapshot.hpp"

namespace propice::app {

class SnapshotExporter {
 public:
  virtual ~SnapshotExporter() = default;
  virtual std::string name() const = 0;
  // Simulated time between outputs [s]; the run publishes snapshots at the smallest.
  virtual double interval() const = 0;
  virtual void begin(const Model& model) = 0;
  virtual void write(const Snapshot& snapshot) = 0;
  // `complete` is false after an interrupt; the exporter says what it wrote.
  virtual void end(bool complete) = 0;
  // What a resumed run needs to go on as this one would (file numbers, series entries), for
  // the run's checkpoint; resume() is called after begin(), before the first write().
  virtual nlohmann::json progress() const { return nlohmann::json::object(); }
  virtual void resume(const nlohmann::json& progress) { (void)progress; }
  // Makes one output of `snapshot` and throws it away, after begin(): its wall time [s] is
  // what each output adds to the run's cost estimate. 0: not measured.
  virtual double timeOneOutput(const Snapshot& snapshot) {
    (void)snapshot;
    return 0;
  }
};

}  // namespace propice::app
