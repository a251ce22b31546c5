// Machine-probe figures made up for tests, so that what the plan and the estimate must do
// with them is known in advance.
#pragma once
#include "core/run/machine_probe.hpp"

namespace propice::test {

// 1 thread: the given per-bond costs and per-step cost, nothing per particle or candidate;
// 2 threads: half the per-bond costs and `perStep2_s`.
inline ProbeFigures fakeProbeFigures(double stencilPerBond_s, double rowsPerBond_s,
                                     double perStep1_s, double perStep2_s) {
  ProbeFigures f;
  f.cpu = "test CPU";
  f.build = "test build";
  ThreadCosts one;
  one.threads = 1;
  one.stencilPerBond_s = stencilPerBond_s;
  one.rowsPerBond_s = rowsPerBond_s;
  one.perStep_s = perStep1_s;
  ThreadCosts two = one;
  two.threads = 2;
  two.stencilPerBond_s = stencilPerBond_s / 2;
  two.rowsPerBond_s = rowsPerBond_s / 2;
  two.perStep_s = perStep2_s;
  f.byThreads = {one, two};
  return f;
}

}  // namespace propice::test
