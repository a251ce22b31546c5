// The cache file: {"format", "cpu", "build", "entries": [one per probe key]}. Anything that
// does not parse or check is treated as absent: the probe costs a fraction of a second, a
// refused run because of a cache file would cost far more.
#include "core/run/probe_cache.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace propice {

namespace {

constexpr int kFormat = 1;

nlohmann::json keyJson(const ProbeKey& k) {
  return {{"horizon_factor", k.horizonFactor},
          {"crushes", k.crushes},
          {"precision", k.precision == Precision::Float ? "float" : "double"},
          {"simd", simdTargetName(k.simd)}};
}

nlohmann::json entryJson(const ProbeFigures& f) {
  nlohmann::json e = keyJson(f.key);
  e["probe_s"] = f.probe_s;
  e["other_busy_cores"] = f.otherBusyCores;
  e["bonds"] = f.bonds;
  e["large_bonds"] = f.largeBonds;
  nlohmann::json threads = nlohmann::json::array();
  for (const ThreadCosts& c : f.byThreads) {
    threads.push_back({{"threads", c.threads},
                       {"stencil_per_bond_s", c.stencilPerBond_s},
                       {"rows_per_bond_s", c.rowsPerBond_s},
                       {"large_stencil_per_bond_s", c.largeStencilPerBond_s},
                       {"large_rows_per_bond_s", c.largeRowsPerBond_s},
                       {"per_particle_s", c.perParticle_s},
                       {"per_step_s", c.perStep_s},
                       {"per_contact_candidate_s", c.perContactCandidate_s}});
  }
  e["by_threads"] = threads;
  return e;
}

// Whether cache entry `e` holds the figures of `key` (keyJson): every field of the key equal.
bool hasKey(const nlohmann::json& e, const nlohmann::json& key) {
  if (!e.is_object()) return false;
  for (const auto& [name, value] : key.items()) {
    if (e.value(name, nlohmann::json()) != value) return false;
  }
  return true;
}

double cost(const nlohmann::json& j, const char* name) {
  const double v = j.at(name).get<double>();
  if (!std::isfinite(v) || v < 0) throw std::runtime_error("bad figure");
  return v;
}

ProbeFigures figuresOf(const nlohmann::json& e, const ProbeKey& key) {
  ProbeFigures f;
  f.key = key;
  f.probe_s = cost(e, "probe_s");
  f.bonds = cost(e, "bonds");
  f.largeBonds = cost(e, "large_bonds");
  f.otherBusyCores = e.value("other_busy_cores", -1.0);
  for (const nlohmann::json& t : e.at("by_threads")) {
    ThreadCosts c;
    c.threads = t.at("threads").get<int>();
    if (c.threads < 1) throw std::runtime_error("bad thread count");
    c.stencilPerBond_s = cost(t, "stencil_per_bond_s");
    c.rowsPerBond_s = cost(t, "rows_per_bond_s");
    c.largeStencilPerBond_s = cost(t, "large_stencil_per_bond_s");
    c.largeRowsPerBond_s = cost(t, "large_rows_per_bond_s");
    c.perParticle_s = cost(t, "per_particle_s");
    c.perStep_s = cost(t, "per_step_s");
    c.perContactCandidate_s = cost(t, "per_contact_candidate_s");
    if (c.rowsPerBond_s <= 0) throw std::runtime_error("no rows figure");
    f.byThreads.push_back(c);
  }
  if (f.byThreads.empty()) throw std::runtime_error("no entries");
  return f;
}

// The file's contents when it is a cache of this CPU and build, else an empty cache of them.
nlohmann::json cacheOf(const std::string& path, const std::string& cpu, const std::string& build) {
  nlohmann::json fresh = {{"format", kFormat}, {"cpu", cpu}, {"build", build}, {"entries", {}}};
  fresh["entries"] = nlohmann::json::array();
  std::ifstream in(path);
  if (!in) return fresh;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format").get<int>() != kFormat || j.at("cpu").get<std::string>() != cpu ||
        j.at("build").get<std::string>() != build || !j.at("entries").is_array()) {
      return fresh;
    }
    return j;
  } catch (const std::exception&) {
    return fresh;
  }
}

}  // namespace

ProbeCacheOptions defaultProbeCacheOptions() {
  ProbeCacheOptions o;
  namespace fs = std::filesystem;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) {
    o.path = (fs::path(xdg) / "propice" / "machine-probe.json").string();
  } else if (home && *home) {
    o.path = (fs::path(home) / ".cache" / "propice" / "machine-probe.json").string();
  }
  const char* fresh = std::getenv("PROPICE_NO_PROBE_CACHE");
  o.reprobe = fresh && *fresh && std::string(fresh) != "0";
  return o;
}

std::optional<ProbeFigures> readProbeCache(const std::string& path, const ProbeKey& key,
                                           const std::string& cpu, const std::string& build) {
  const nlohmann::json cache = cacheOf(path, cpu, build);
  const nlohmann::json wanted = keyJson(key);
  for (const nlohmann::json& e : cache["entries"]) {
    try {
      if (!hasKey(e, wanted)) continue;
      ProbeFigures f = figuresOf(e, key);
      f.cpu = cpu;
      f.build = build;
      f.fromCache = true;
      return f;
    } catch (const std::exception&) {
      return std::nullopt;  // a damaged entry: probed again and replaced
    }
  }
  return std::nullopt;
}

bool writeProbeCache(const std::string& path, const ProbeFigures& figures) {
  namespace fs = std::filesystem;
  nlohmann::json cache = cacheOf(path, figures.cpu, figures.build);
  const nlohmann::json key = keyJson(figures.key);
  nlohmann::json kept = nlohmann::json::array();
  for (const nlohmann::json& e : cache["entries"]) {
    if (!hasKey(e, key)) kept.push_back(e);
  }
  kept.push_back(entryJson(figures));
  cache["entries"] = kept;
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  // Written beside the file and renamed over it: two runs starting together each leave a
  // whole file, never a mixed one.
  const std::string part = path + ".part" + std::to_string(::getpid());
  {
    std::ofstream out(part);
    if (!out) return false;
    out << cache.dump(2) << "\n";
    if (!out) return false;
  }
  fs::rename(part, path, ec);
  if (!ec) return true;
  fs::remove(part, ec);
  return false;
}

ProbeFigures cachedProbe(const ProbeKey& key, const ProbeCacheOptions& options) {
  if (!options.path.empty() && !options.reprobe) {
    if (auto cached = readProbeCache(options.path, key, cpuModelName(), buildId())) {
      if (!probeTakenUnderLoad(*cached)) return *cached;
      const double load = options.loadNow ? options.loadNow() : otherBusyCoresNow();
      if (load < 0 || load > kBusyProbeCores) return *cached;  // still busy: keep it
    }
  }
  ProbeFigures f = options.probe ? options.probe(key) : probeMachine(key);
  // Cached even when other processes shared the cores (probeTakenUnderLoad): a run that
  // probed again each time would pay the probe every time and could choose its layout
  // differently from run to run. The first run that finds the machine quiet replaces it.
  if (!options.path.empty()) writeProbeCache(options.path, f);
  return f;
}

}  // namespace propice
