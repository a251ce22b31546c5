#include "core/base/simd_target.hpp"

#include <hwy/highway.h>
#include <hwy/targets.h>

#include <cstdlib>

#include "core/base/errors.hpp"

namespace propice {

namespace {

struct TargetInfo {
  SimdTarget target;
  const char* name;
  std::int64_t highwayBits;  // the Highway targets that run this one's passes
};

// Best first. The Highway bits of targets this architecture does not compile are 0 in
// HWY_TARGETS, so a target is runnable only if the build has it and the CPU supports it.
constexpr TargetInfo kTargets[] = {
    {SimdTarget::Avx512, "avx512", HWY_AVX3}, {SimdTarget::Avx2, "avx2", HWY_AVX2},
    {SimdTarget::Sse4, "sse4", HWY_SSE4},     {SimdTarget::Sve2, "sve2", HWY_SVE2},
    {SimdTarget::Sve, "sve", HWY_SVE},        {SimdTarget::Neon, "neon", HWY_NEON},
    {SimdTarget::Scalar, "scalar", 0},
};

bool runs(const TargetInfo& t) {
  if (t.target == SimdTarget::Scalar) return true;
  return (t.highwayBits & HWY_TARGETS & hwy::SupportedTargets()) != 0;
}

}  // namespace

const char* simdTargetName(SimdTarget target) {
  for (const TargetInfo& t : kTargets) {
    if (t.target == target) return t.name;
  }
  return "scalar";
}

unsigned simdTargetDoubleLanes(SimdTarget target) {
  switch (target) {
    case SimdTarget::Avx512:
      return 8;
    case SimdTarget::Avx2:
      return 4;
    case SimdTarget::Sse4:
    case SimdTarget::Neon:
      return 2;
    case SimdTarget::Sve:
    case SimdTarget::Sve2:
      return 0;  // scalable: known only on the CPU
    case SimdTarget::Scalar:
      break;
  }
  return 1;
}

const std::vector<std::string>& simdTargetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all{"best"};
    for (const TargetInfo& t : kTargets) all.emplace_back(t.name);
    return all;
  }();
  return names;
}

std::vector<SimdTarget> runnableSimdTargets() {
  std::vector<SimdTarget> out;
  for (const TargetInfo& t : kTargets) {
    if (runs(t)) out.push_back(t.target);
  }
  return out;
}

std::string runnableSimdTargetList() {
  std::string list;
  for (SimdTarget t : runnableSimdTargets()) {
    list += list.empty() ? "" : ", ";
    list += simdTargetName(t);
  }
  return list;
}

SimdTarget resolveSimdTarget(std::string_view requested, const std::string& where) {
  std::string name(requested);
  std::string source = where;
  if (const char* fromEnvironment = std::getenv(kSimdEnvironmentVariable);
      fromEnvironment && *fromEnvironment) {
    name = fromEnvironment;
    source = std::string(kSimdEnvironmentVariable) + " (or --simd)";
  }
  if (name == "best") return runnableSimdTargets().front();
  for (const TargetInfo& t : kTargets) {
    if (name != t.name) continue;
    if (!runs(t)) {
      throw InputError(source, "\"" + name + "\": this CPU or build does not run it; it runs: " +
                                   runnableSimdTargetList() + " (or \"best\")");
    }
    return t.target;
  }
  std::string allowed;
  for (const std::string& n : simdTargetNames()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw InputError(source, "\"" + name + "\" is not an instruction set; allowed: " + allowed);
}

}  // namespace propice
