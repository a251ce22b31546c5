// libFuzzer target over everything a user types: a scene file, a propeller geometry file and
// `--set` lines, as one input split into those three parts (tests/fuzz/input_parts.hpp), so
// that one binary, one corpus and one CI step cover the three readers and cross-over can
// carry a key from a scene into an override. Every input must end in a result or an
// InputError; any other exception escapes and libFuzzer reports it as a crash. Past the
// readers, a scene that parses goes through the run estimate and its refusal, and one that
// the estimate calls small is built, with the heap it takes held to the estimate.
#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/errors.hpp"
#include "core/bodies/propeller.hpp"
#include "core/model/model.hpp"
#include "core/run/run_estimate.hpp"
#include "core/scene/scene.hpp"
#include "tests/fuzz/heap_peak.hpp"
#include "tests/fuzz/input_parts.hpp"

namespace propice::fuzz {

namespace {

// Relative geometry paths in the seeds (assets/scenes/*.toml) resolve as in the shipped scenes.
const std::string kSceneName = std::string(PROPICE_ASSET_DIR) + "/scenes/fuzz-input.toml";

// Reading a scene takes memory in proportion to its text, never to a number in it: a few
// hundred times the text (toml++'s nodes, the messages) and well below this.
constexpr double kReadHeapBytes = 64e6;

// Only models this small are built: with the sanitizers a build of a few hundred particles
// takes about a millisecond, of 2,000 several, and at 2,000 the builds took most of the
// fuzzer's time. The heap of the build is held to the estimate; kBuildEstimateBytes keeps out
// the small blocks with very many bonds.
constexpr double kBuildParticles = 500;
constexpr double kBuildEstimateBytes = 64e6;
// What a build may take beyond the estimate's model part (memoryBytes less the process's
// kProcessBaseBytes): the fixed small tables of a model (material, stencil, group spheres,
// the scene's copies), a part of the process base the estimate does not count per particle.
constexpr double kBuildSlackBytes = 16e6;

// Geometry files a built model may read: the shipped ones only, so that a fuzzed path never
// reads /dev/zero or the fuzzer's own files.
bool geometryIsShipped(const Scene& scene) {
  const std::string assets =
      std::filesystem::weakly_canonical(std::filesystem::path(PROPICE_ASSET_DIR)).string() + "/";
  for (const BodySpec& b : scene.bodies) {
    if (b.shape == BodyShape::Propeller && b.geometryFile.rfind(assets, 0) != 0) return false;
  }
  return true;
}

[[noreturn]] void failHeap(const char* what, double peak, double limit) {
  std::fprintf(stderr, "fuzz_inputs: %s took %.0f bytes of heap, more than %.0f\n", what, peak,
               limit);
  std::abort();
}

void fuzzScene(const std::string& text, const std::vector<std::string>& overrides) {
  HeapPeak heap;
  Scene scene;
  RunEstimate estimate;
  try {
    scene = parseScene(text, kSceneName, overrides);
    // The estimate reads a propeller's geometry file for its panels.
    estimate = estimateRun(scene, 1);
    if (heap.peakBytes() > kReadHeapBytes) {
      failHeap("reading the scene", heap.peakBytes(), kReadHeapBytes);
    }
    refuseUnfitRun(scene, estimate, availableMemoryBytes(), false);
  } catch (const InputError&) {
    return;
  }
  if (!(estimate.particles <= kBuildParticles) ||
      !(estimate.memoryBytes <= kProcessBaseBytes + kBuildEstimateBytes) ||
      !geometryIsShipped(scene)) {
    return;
  }
  try {
    heap.restart();
    const auto model = buildModel(scene);
    const double modelBytes = estimate.memoryBytes - kProcessBaseBytes + kBuildSlackBytes;
    if (heap.peakBytes() > modelBytes) failHeap("building the model", heap.peakBytes(), modelBytes);
  } catch (const InputError&) {
  }
}

void fuzzGeometry(const std::string& text) {
  try {
    const PropellerGeometry g = parsePropellerGeometry(text, "fuzz-propeller.toml");
    // The coarsest mesh the scene keys allow (radial_panels 2, chordwise_panels 3): a
    // geometry that passes its checks must mesh.
    buildPropellerMesh(g, 2, 3);
  } catch (const InputError&) {
  }
}

}  // namespace

}  // namespace propice::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One OpenMP thread: the build is then deterministic and the heap hooks see one thread.
  // (libgomp has read OMP_NUM_THREADS before main, so setting the variable here is too late.)
  omp_set_num_threads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace propice::fuzz;
  const InputParts parts = splitInput(std::string(reinterpret_cast<const char*>(data), size));
  if (!parts.scene.empty() || !parts.overrides.empty()) fuzzScene(parts.scene, parts.overrides);
  if (!parts.geometry.empty()) fuzzGeometry(parts.geometry);
  return 0;
}
