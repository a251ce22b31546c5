// The most heap a stretch of code held at once, from the sanitizer allocator's hooks: the fuzz
// target holds reading a scene to a fixed bound and building a model to the run estimate, so
// that a count in the input that allocates in proportion to itself fails even when it fits.
#pragma once

namespace propice::fuzz {

class HeapPeak {
 public:
  HeapPeak() { restart(); }
  // From now on: the peak counts from the heap held at this moment.
  void restart();
  // Bytes above the heap at the last restart, at the most (never below 0).
  double peakBytes() const;

 private:
  long long base_ = 0;
};

}  // namespace propice::fuzz
