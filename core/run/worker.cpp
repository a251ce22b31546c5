// The worker thread's loop: commands, steps, snapshots, pacing.
#include "core/run/worker.hpp"

#include <chrono>
#include <cmath>

#include "core/run/snapshot_builder.hpp"
#include "core/run/team_fit.hpp"

namespace propice {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

SimulationWorker::SimulationWorker(std::shared_ptr<const Model> model, SnapshotSink& sink,
                                   WorkerOptions options, StepObserver observer)
    : SimulationWorker(model, makeInitialState(*model), sink, options, std::move(observer)) {}

SimulationWorker::SimulationWorker(std::shared_ptr<const Model> model, State initial,
                                   SnapshotSink& sink, WorkerOptions options, StepObserver observer)
    : model_(std::move(model)),
      sink_(sink),
      options_(options),
      observer_(std::move(observer)),
      state_(std::move(initial)) {
  running_ = options_.startRunning;
  threads_ = steppingThreads(*model_, options_.threads);
  stepsDone_ = state_.step;
}

SimulationWorker::~SimulationWorker() {
  post({CommandKind::Stop});
  join();
}

void SimulationWorker::start() {
  thread_ = std::thread([this] { loop(); });
}

void SimulationWorker::join() {
  if (thread_.joinable()) thread_.join();
}

void SimulationWorker::post(const Command& command) {
  std::lock_guard lock(commandMutex_);
  commands_.push_back(command);
}

std::future<void> SimulationWorker::visit(StateVisit visit) {
  std::packaged_task<void(const Model&, const State&, double)> task(std::move(visit));
  std::future<void> done = task.get_future();
  std::lock_guard lock(commandMutex_);
  visits_.push_back(std::move(task));
  return done;
}

void SimulationWorker::runVisits() {
  std::vector<std::packaged_task<void(const Model&, const State&, double)>> pending;
  {
    std::lock_guard lock(commandMutex_);
    pending.swap(visits_);
  }
  for (auto& task : pending) task(*model_, state_, lastPublishSim_);
}

bool SimulationWorker::applyCommands() {
  runVisits();
  std::vector<Command> pending;
  {
    std::lock_guard lock(commandMutex_);
    pending.swap(commands_);
  }
  for (const Command& c : pending) {
    switch (c.kind) {
      case CommandKind::Run:
        running_ = true;
        break;
      case CommandKind::Pause:
        running_ = false;
        pendingSteps_ = 0;
        break;
      case CommandKind::Step:
        running_ = false;
        pendingSteps_ += c.steps;
        break;
      case CommandKind::Reset:
        state_ = makeInitialState(*model_);
        stepsDone_ = 0;
        running_ = false;
        pendingSteps_ = 0;
        publish({});
        break;
      case CommandKind::SetSpeedLimit:
        options_.speedLimit = c.value;
        break;
      case CommandKind::Stop:
        return false;
    }
  }
  return true;
}

void SimulationWorker::publish(const RunStats& stats) {
  RunStats s = stats;
  s.stepsPerSecond = stepsPerSecond_.load();
  s.bondUpdatesPerSecond = s.stepsPerSecond * static_cast<double>(model_->bonds.size());
  s.activeFraction = state_.activeFraction;
  sink_.publish(makeSnapshot(*model_, state_, s));
  lastPublishedStep_ = state_.step;
}

void SimulationWorker::loop() {
  SteppingTeam team(threads_, options_.fitTeamToFreeCores);
  auto simDue = [&] {
    return options_.publishEverySim_s > 0 &&
           state_.time - lastPublishSim_ >= options_.publishEverySim_s * (1 - 1e-9);
  };
  if (std::isnan(options_.resumedLastPublishSim_s)) {
    publish({});
    lastPublishSim_ = state_.time;
  } else {
    // The decision the stopped run had not yet made for this state.
    lastPublishSim_ = options_.resumedLastPublishSim_s;
    if (simDue()) {
      publish({});
      lastPublishSim_ = state_.time;
    }
  }
  auto lastPublishWall = Clock::now();
  // Rate over a sliding window of steps, for the status bar and the ETA.
  auto rateStart = Clock::now();
  std::uint64_t rateSteps = 0;
  // Pacing for the speed limit: simulated time is kept behind wall time * limit.
  auto paceStart = Clock::now();
  double paceSim0 = state_.time;
  bool wasRunning = running_;
  while (true) {
    if (!applyCommands()) break;
    const bool endReached =
        options_.stopAtEnd && static_cast<long>(state_.step) >= model_->time.steps;
    if (endReached) break;
    const bool advance = running_ || pendingSteps_ > 0;
    if (!advance) {
      wasRunning = false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (!wasRunning) {
      paceStart = Clock::now();
      paceSim0 = state_.time;
      wasRunning = true;
    }
    if (options_.speedLimit > 0) {
      const double allowed = paceSim0 + options_.speedLimit * secondsSince(paceStart);
      if (state_.time > allowed) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
    }
    const StepStats stats = step(*model_, state_);
    if (pendingSteps_ > 0) --pendingSteps_;
    stepsDone_ = state_.step;
    ++rateSteps;
    team.afterStep();
    const double rateWindow = secondsSince(rateStart);
    if (rateWindow > 0.5) {
      stepsPerSecond_ = rateSteps / rateWindow;
      rateStart = Clock::now();
      rateSteps = 0;
    }
    if (observer_ && !observer_(*model_, state_, stats)) {
      stoppedEarly_ = true;
      break;
    }
    const bool simIsDue = simDue();
    const bool wallDue = options_.publishEveryWall_s > 0 &&
                         secondsSince(lastPublishWall) >= options_.publishEveryWall_s;
    const bool stepDone = !running_ && pendingSteps_ == 0;  // show a single step at once
    if (simIsDue || wallDue || stepDone) {
      RunStats rs;
      publish(rs);
      if (simIsDue) lastPublishSim_ = state_.time;
      lastPublishWall = Clock::now();
    }
  }
  stepsByTeamSize_ = team.stepsBySize();
  // The last state is always shown (the batch tool's final frame).
  if (state_.step != lastPublishedStep_) publish({});
  runVisits();
  running_ = false;
  finished_ = true;
  sink_.close();
}

}  // namespace propice
