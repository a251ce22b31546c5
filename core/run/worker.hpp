// SimulationWorker: runs the time stepping in its own thread, publishes Snapshots to a
// sink, and takes commands (run, pause, step, reset, speed limit, stop) through a queue.
// Shared by the batch tool and the GUI (as MuJoCo's simulate runs physics in a thread).
#pragma once
#include <atomic>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/integrator.hpp"
#include "core/run/snapshot_channel.hpp"

namespace propice {

enum class CommandKind { Run, Pause, Step, Reset, SetSpeedLimit, Stop };

struct Command {
  CommandKind kind = CommandKind::Run;
  long steps = 1;    // Step: how many
  double value = 0;  // SetSpeedLimit: simulated seconds per wall second (0 = unlimited)
};

struct WorkerOptions {
  bool startRunning = true;
  bool stopAtEnd = true;          // stop after model.time.steps (batch); GUI may go on
  double publishEverySim_s = 0;   // publish when this much simulated time has passed
  double publishEveryWall_s = 0;  // and/or when this much wall time has passed
  double speedLimit = 0;          // simulated seconds per wall second, 0 = unlimited
  int threads = 0;                // OpenMP threads for stepping; 0: steppingThreads' choice
  // Fit the team to the cores other processes leave free while stepping (core/run/team_fit.hpp):
  // fewer threads than `threads` while others keep a core busy. For a plan's choice of threads,
  // not for a count the user asked for.
  bool fitTeamToFreeCores = false;
  // A run resumed from a checkpoint: the simulated time of the last snapshot published before
  // it (lastPublishSim()). The worker then publishes the first state only if it is due, as
  // the run that wrote the checkpoint would have; NaN: a run from its start.
  double resumedLastPublishSim_s = std::numeric_limits<double>::quiet_NaN();
};

// Called on the worker thread after every step, with the state read-only (CSV rows,
// progress). Must be quick; it runs between steps. Returning false ends the run.
using StepObserver = std::function<bool(const Model&, const State&, const StepStats&)>;

// Work on the live state from outside the worker (a checkpoint of the GUI's run): called on the
// worker thread between two steps with the model, the state and lastPublishSim().
using StateVisit = std::function<void(const Model&, const State&, double lastPublishSim)>;

class SimulationWorker {
 public:
  SimulationWorker(std::shared_ptr<const Model> model, SnapshotSink& sink, WorkerOptions options,
                   StepObserver observer = {});
  // Continues from `initial` (a checkpoint's state) instead of t = 0.
  SimulationWorker(std::shared_ptr<const Model> model, State initial, SnapshotSink& sink,
                   WorkerOptions options, StepObserver observer = {});
  ~SimulationWorker();
  SimulationWorker(const SimulationWorker&) = delete;
  SimulationWorker& operator=(const SimulationWorker&) = delete;

  void start();
  void post(const Command& command);
  // Runs `visit` between two steps (within a step, or 5 ms when paused); the future is ready
  // once it has run and rethrows what it threw. Visits still queued when the run ends run then.
  std::future<void> visit(StateVisit visit);
  // Blocks until the thread has finished (end of run or Stop).
  void join();

  // Cheap progress figures, readable from any thread.
  std::uint64_t stepsDone() const { return stepsDone_.load(); }
  // True when the observer ended the run before the last step.
  bool stoppedEarly() const { return stoppedEarly_.load(); }
  bool running() const { return running_.load(); }
  bool finished() const { return finished_.load(); }
  double stepsPerSecond() const { return stepsPerSecond_.load(); }
  // The simulated time [s] of the last snapshot published for the simulated-time cadence.
  // Read it only on the worker thread (from the step observer), for a checkpoint.
  double lastPublishSim() const { return lastPublishSim_; }
  // The OpenMP threads the worker steps with (set in its own thread: ICVs are per thread).
  int threads() const { return threads_; }
  // Steps taken at each team size (index: threads; read after join()). With
  // WorkerOptions::fitTeamToFreeCores the team may have stepped with fewer than threads().
  const std::vector<std::uint64_t>& stepsByTeamSize() const { return stepsByTeamSize_; }
  // The live state; read it only before start() or after join() (the thread owns it while
  // running).
  const State& finalState() const { return state_; }
  const Model& model() const { return *model_; }

 private:
  void loop();
  void publish(const RunStats& stats);
  bool applyCommands();  // false when asked to stop
  void runVisits();

  std::shared_ptr<const Model> model_;
  SnapshotSink& sink_;
  WorkerOptions options_;
  StepObserver observer_;
  State state_;
  std::thread thread_;
  int threads_ = 1;
  std::vector<std::uint64_t> stepsByTeamSize_;
  std::mutex commandMutex_;
  std::vector<Command> commands_;
  std::vector<std::packaged_task<void(const Model&, const State&, double)>> visits_;
  long pendingSteps_ = 0;
  std::uint64_t lastPublishedStep_ = ~std::uint64_t{0};
  double lastPublishSim_ = 0;
  std::atomic<std::uint64_t> stepsDone_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> finished_{false};
  std::atomic<bool> stoppedEarly_{false};
  std::atomic<double> stepsPerSecond_{0};
};

}  // namespace propice
