// The machine probe's figures kept between runs, so that a run pays for the probe once per
// machine and build: one small JSON file in the user's cache directory
// ($XDG_CACHE_HOME/propice/machine-probe.json, else ~/.cache/propice/...). A missing,
// unreadable, damaged or stale file (another CPU or build) is probed again, never an error.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "core/run/machine_probe.hpp"

namespace propice {

struct ProbeCacheOptions {
  std::string path;      // the cache file; empty: no cache (probe every time, write nothing)
  bool reprobe = false;  // probe even if the file holds the figures, and store the new ones
  // The cores other processes keep busy now (< 0: not known); empty: otherBusyCoresNow().
  // Asked only when the cached figures were taken under load (tests replace it).
  std::function<double()> loadNow;
  // The probe itself; empty: probeMachine (tests replace it).
  std::function<ProbeFigures(const ProbeKey&)> probe;
};

// The default cache file, and PROPICE_NO_PROBE_CACHE=1 in the environment as `reprobe`.
ProbeCacheOptions defaultProbeCacheOptions();

// The figures for `key` that `path` holds for this CPU and build, if it holds them.
std::optional<ProbeFigures> readProbeCache(const std::string& path, const ProbeKey& key,
                                           const std::string& cpu, const std::string& build);
// Adds or replaces `figures` in `path` (keeping the entries of other keys of the same CPU and
// build, dropping the rest), written atomically; false when the file cannot be written.
bool writeProbeCache(const std::string& path, const ProbeFigures& figures);

// The cached figures, else a fresh probe stored in the cache. Cached figures taken under load
// (probeTakenUnderLoad) are probed again, and replaced, once the machine is quiet: a probe
// that shared its cores could otherwise fix a poor layout or thread count for good.
ProbeFigures cachedProbe(const ProbeKey& key, const ProbeCacheOptions& options);

}  // namespace propice
