#include "core/ice/lattice_stencil.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "core/ice/particle_order.hpp"

namespace propice {

namespace {

constexpr std::uint8_t kNoClass = 255;

struct Offset {
  int slow, mid, fast;
  std::uint8_t lengthClass;
};

// The half of the stencil with partners later in kernel order (lexicographic in slow, mid,
// fast), each with the bond class of its length; false (whyNot set) when a length has no
// class in `bonds` or sits on the horizon to within round-off.
bool halfStencil(const BondList& bonds, double dx, double horizon, std::vector<Offset>& out,
                 std::string* whyNot) {
  const double h = horizon / dx;
  const int reach = static_cast<int>(std::floor(h + 1e-9));
  // The fast offset outermost: tasks to one neighbour run at fast offsets f and f + 1 write
  // overlapping, shifted lane windows, and a load that partly overlaps a store still in flight
  // cannot take its data from the store (a stall of ~20 cycles). With f outermost a
  // neighbour run comes up again only after all the others.
  for (int f = -reach; f <= reach; ++f)
    for (int s = 0; s <= reach; ++s)
      for (int m = -reach; m <= reach; ++m) {
        if (!(s > 0 || (s == 0 && (m > 0 || (m == 0 && f > 0))))) continue;
        const double len2 = static_cast<double>(s * s + m * m + f * f);
        if (std::abs(len2 - h * h) < 1e-9 * h * h) {
          *whyNot = "a lattice distance equals the horizon to round-off";
          return false;
        }
        if (len2 > h * h) continue;
        const double len = std::sqrt(len2);
        // kNoClass: a length no bond has, possible only when no two particles are that far
        // apart (a BondList has at most 255 classes, so 255 is never a class index).
        std::uint8_t cls = kNoClass;
        for (std::size_t c = 0; c < bonds.classLength.size(); ++c) {
          if (std::abs(bonds.classLength[c] / dx - len) < 1e-6) cls = static_cast<std::uint8_t>(c);
        }
        out.push_back({s, m, f, cls});
      }
  return true;
}

}  // namespace

std::optional<LatticeStencil> buildLatticeStencil(const std::vector<Vec3>& reference,
                                                  const BondList& bonds, double dx, double horizon,
                                                  std::string* whyNot) {
  std::string ignored;
  if (!whyNot) whyNot = &ignored;
  const std::size_t n = reference.size();
  if (n == 0 || !(dx > 0) || n >= (std::size_t{1} << 31)) {
    *whyNot = "no particles";
    return std::nullopt;
  }
  const Bounds3 bounds = boundsOf(reference);
  const Vec3& lo = bounds.lo;
  const Vec3 span = bounds.span();
  // The model's own axes (particle_order.hpp), so that on a model ordered by localityOrder the
  // kernel order is the model's.
  const std::array<int, 3> axes = latticeAxes(span);
  const int slow = axes[0], mid = axes[1], fast = axes[2];
  std::array<long, 3> extent{};
  for (int a = 0; a < 3; ++a) extent[a] = std::lround(span[a] / dx) + 1;
  if (extent[fast] > 65535) {
    *whyNot = "a run longer than 65535 sites";
    return std::nullopt;
  }
  // Each particle's site, checked to lie on the lattice.
  std::vector<std::uint64_t> site(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<long, 3> k{};
    for (int a = 0; a < 3; ++a) {
      const double u = (reference[i][a] - lo[a]) / dx;
      k[a] = std::lround(u);
      if (std::abs(u - static_cast<double>(k[a])) > 1e-6) {
        *whyNot = "particles are not on one simple cubic lattice";
        return std::nullopt;
      }
    }
    site[i] = (static_cast<std::uint64_t>(k[slow]) * static_cast<std::uint64_t>(extent[mid]) +
               static_cast<std::uint64_t>(k[mid])) *
                  static_cast<std::uint64_t>(extent[fast]) +
              static_cast<std::uint64_t>(k[fast]);
  }
  LatticeStencil st;
  st.fastAxis = fast;
  st.order.resize(n);
  std::iota(st.order.begin(), st.order.end(), 0u);
  std::sort(st.order.begin(), st.order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return site[a] < site[b]; });
  for (std::size_t p = 1; p < n; ++p) {
    if (site[st.order[p]] == site[st.order[p - 1]]) {
      *whyNot = "two particles on one lattice site";
      return std::nullopt;
    }
  }
  const auto fastOf = [&](std::uint64_t s) { return static_cast<long>(s % extent[fast]); };
  const auto rowOf = [&](std::uint64_t s) { return static_cast<long>(s / extent[fast]); };
  // Runs, and each lattice row's runs (rows are (slow, mid) pairs, CSR over row id).
  const long rows = static_cast<long>(extent[slow] * extent[mid]);
  if (rows > static_cast<long>(4 * n + 1024)) {
    *whyNot = "the particles fill too little of their bounding box";
    return std::nullopt;
  }
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint64_t s = site[st.order[p]];
    if (p > 0 && site[st.order[p - 1]] + 1 == s && fastOf(s) > 0) {
      ++st.runs.back().length;
    } else {
      st.runs.push_back({static_cast<std::uint32_t>(p), 1, 0, 0});
    }
  }
  std::vector<std::uint32_t> rowFirstRun(static_cast<std::size_t>(rows) + 1, 0);
  for (const StencilRun& r : st.runs) ++rowFirstRun[rowOf(site[st.order[r.start]]) + 1];
  std::partial_sum(rowFirstRun.begin(), rowFirstRun.end(), rowFirstRun.begin());

  std::vector<Offset> offsets;
  if (!halfStencil(bonds, dx, horizon, offsets, whyNot)) return std::nullopt;

  std::size_t bond = 0;
  for (StencilRun& a : st.runs) {
    a.firstTask = static_cast<std::uint32_t>(st.tasks.size());
    const std::uint64_t s0 = site[st.order[a.start]];
    const long row = rowOf(s0), f0 = fastOf(s0);
    const long rs = row / extent[mid], rm = row % extent[mid];
    for (const Offset& o : offsets) {
      const long ts = rs + o.slow, tm = rm + o.mid;
      if (ts < 0 || ts >= extent[slow] || tm < 0 || tm >= extent[mid]) continue;
      const long target = ts * extent[mid] + tm;
      for (std::uint32_t b = rowFirstRun[target]; b < rowFirstRun[target + 1]; ++b) {
        const StencilRun& rb = st.runs[b];
        const long g0 = fastOf(site[st.order[rb.start]]);
        // Run position k has its partner at fast coordinate f0 + k + df, inside [g0, g0 + len).
        const long kBegin = std::max(0L, g0 - f0 - o.fast);
        const long kEnd = std::min<long>(a.length, g0 + rb.length - f0 - o.fast);
        if (kBegin >= kEnd) continue;
        if (o.lengthClass == kNoClass) {
          *whyNot = "the bonds are not every lattice pair within the horizon";
          return std::nullopt;
        }
        StencilTask t{};
        t.delta = static_cast<std::int32_t>(static_cast<long>(rb.start) + f0 + o.fast - g0 -
                                            static_cast<long>(a.start));
        t.begin = static_cast<std::uint16_t>(kBegin);
        t.end = static_cast<std::uint16_t>(kEnd);
        t.firstBond = static_cast<std::uint32_t>(bond);
        t.lengthClass = o.lengthClass;
        st.tasks.push_back(t);
        bond += static_cast<std::size_t>(kEnd - kBegin);
      }
    }
    a.taskCount = static_cast<std::uint32_t>(st.tasks.size()) - a.firstTask;
  }
  st.bonds = bond;
  if (bond != bonds.size()) {
    *whyNot = "the bonds are not every lattice pair within the horizon";
    return std::nullopt;
  }
  return st;
}

void forEachStencilBond(
    const LatticeStencil& stencil,
    const std::function<void(std::size_t, std::uint32_t, std::uint32_t)>& visit) {
  for (const StencilRun& run : stencil.runs) {
    for (std::uint32_t t = run.firstTask; t < run.firstTask + run.taskCount; ++t) {
      const StencilTask& task = stencil.tasks[t];
      for (std::uint32_t k = task.begin; k < task.end; ++k) {
        const std::uint32_t p = run.start + k;
        visit(task.firstBond + (k - task.begin), stencil.order[p],
              stencil.order[static_cast<std::uint32_t>(static_cast<std::int64_t>(p) + task.delta)]);
      }
    }
  }
}

}  // namespace propice
