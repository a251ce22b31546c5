// Checkpoint file: a magic line, the format and propice version, the payload (run, scene,
// state), then the payload's length and an FNV-1a checksum of everything before them.
#include "core/run/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <type_traits>
#include <vector>

#include "core/base/errors.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"

#ifndef PROPICE_VERSION
#define PROPICE_VERSION "unknown"
#endif

namespace propice {

namespace {

constexpr char kMagic[] = "PROPICE CHECKPOINT\n";
constexpr std::size_t kMagicBytes = sizeof kMagic - 1;
// 2: the bond layout after the thread count; 3: the particles' panel entries (crushing at the
// panels) and their crushed-through flags.
constexpr std::uint32_t kFormat = 3;
constexpr std::size_t kTrailerBytes = 2 * sizeof(std::uint64_t);

std::uint64_t fnv1a(const unsigned char* data, std::size_t n, std::uint64_t h) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}
constexpr std::uint64_t kFnvBasis = 14695981039346656037ull;

// Plain values are copied as bytes: numbers, Eigen's fixed-size vectors, pairs and structs
// of them (standard layout and nothing to free, so no pointer inside; Eigen's and std::pair's
// copy constructors only keep them from being "trivially copyable").
template <class T>
constexpr bool kPlain =
    std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>;

// Appends fields to a byte buffer: plain values as bytes, vectors as a count and their
// elements, anything else through its fields() below.
class Writer {
 public:
  template <class T>
  void field(const T& v) {
    if constexpr (kPlain<T>) {
      const auto* p = reinterpret_cast<const unsigned char*>(&v);
      bytes.insert(bytes.end(), p, p + sizeof(T));
    } else {
      fields(*this, v);
    }
  }
  template <class T>
  void field(const std::vector<T>& v) {
    field<std::uint64_t>(v.size());
    if constexpr (kPlain<T>) {
      const auto* p = reinterpret_cast<const unsigned char*>(v.data());
      bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
    } else {
      for (const T& e : v) field(e);
    }
  }
  void field(const std::string& s) {
    field<std::uint64_t>(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  std::vector<unsigned char> bytes;
};

// Reads the same fields back; running past the end throws (a file that passed its checksum
// cannot, but a reader never trusts a length).
class Reader {
 public:
  Reader(const std::vector<unsigned char>& bytes, std::size_t begin, std::size_t end,
         std::string path)
      : bytes_(bytes), at_(begin), end_(end), path_(std::move(path)) {}
  template <class T>
  void field(T& v) {
    if constexpr (kPlain<T>) {
      take(&v, sizeof(T));
    } else {
      fields(*this, v);
    }
  }
  template <class T>
  void field(std::vector<T>& v) {
    const std::uint64_t n = count();
    if constexpr (kPlain<T>) {
      if (n > (end_ - at_) / sizeof(T)) truncated();
      v.resize(n);
      take(v.data(), n * sizeof(T));
    } else {
      // Every element takes at least a byte: a damaged count cannot allocate without end.
      if (n > end_ - at_) truncated();
      v.resize(n);
      for (T& e : v) field(e);
    }
  }
  void field(std::string& s) {
    const std::uint64_t n = count();
    if (n > end_ - at_) truncated();
    s.assign(reinterpret_cast<const char*>(bytes_.data() + at_), n);
    at_ += n;
  }
  template <class T>
  T value() {
    T v;
    field(v);
    return v;
  }
  std::size_t at() const { return at_; }

 private:
  std::uint64_t count() {
    std::uint64_t n = 0;
    take(&n, sizeof n);
    return n;
  }
  void take(void* out, std::size_t n) {
    if (n > end_ - at_) truncated();
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy may not get
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  [[noreturn]] void truncated() const {
    throw InputError(path_, "the checkpoint is truncated or damaged; it cannot be resumed");
  }
  const std::vector<unsigned char>& bytes_;
  std::size_t at_, end_;
  std::string path_;
};

// The fields of each record, listed once for writing (a const record) and for reading.
template <class T, class Record>
concept RecordOf = std::is_same_v<std::remove_const_t<T>, Record>;

template <class Io>
void fields(Io& io, RecordOf<BodyLoad> auto& load) {
  io.field(load.angle_rad);
  io.field(load.total);
  io.field(load.perGroup);
}
template <class Io>
void fields(Io& io, RecordOf<LoadSample> auto& sample) {
  io.field(sample.time_s);
  io.field(sample.bodies);
}
template <class Io>
void fields(Io& io, RecordOf<LoadRecorder::Record> auto& loads) {
  io.field(loads.interval);
  io.field(loads.intervalStart);
  io.field(loads.totalImpulse);
  io.field(loads.pending);
  io.field(loads.history);
}
template <class Io>
void fields(Io& io, RecordOf<UnbondedPairs::Record> auto& pairs) {
  io.field(pairs.at);
  io.field(pairs.listed);
  io.field(pairs.pairs);
}
// Every field of State that a later step or the run's outputs read; of the Workspace, which
// is scratch, only the previous positions. The load recorder and the fast kernel's
// unbonded-pair list follow (their records), since they are not plain fields.
template <class Io, class S>
void stateFields(Io& io, S& s) {
  io.field(s.time);
  io.field(s.step);
  io.field(s.position);
  io.field(s.velocity);
  io.field(s.force);
  io.field(s.broken);
  io.field(s.brokenCount);
  io.field(s.stretchLimit);
  io.field(s.plasticSet);
  io.field(s.brokenBonds);
  io.field(s.active);
  io.field(s.rowActive);
  io.field(s.activeFraction);
  io.field(s.activeHistory);
  io.field(s.layerDetached);
  io.field(s.layerCheckedBrokenBonds);
  io.field(s.elasticEnergy);
  io.field(s.shortRangeEnergy);
  io.field(s.ledger);
  io.field(s.initialStoredEnergy);
  io.field(s.contactImpulseOnIce);
  io.field(s.supportImpulseOnIce);
  io.field(s.initialMomentum);
  io.field(s.contactEvents);
  io.field(s.panelEntry);
  io.field(s.crushedThrough);
  io.field(s.heldForce);
  io.field(s.indenterForce);
  io.field(s.work.previousPosition);
}

void writeState(Writer& w, const State& s) {
  stateFields(w, s);
  w.field(s.loads.record());
  w.field(unbondedPairsRecord(s));
}

template <class T>
void expectSize(const std::vector<T>& v, std::size_t n, const char* what, const std::string& path) {
  if (v.size() != n) {
    throw InputError(path, std::string("the checkpoint's ") + what + " do not match the model " +
                               "its scene builds; it cannot be resumed");
  }
}

void readState(Reader& r, const Model& model, State& s, const std::string& path) {
  const std::size_t n = model.particleCount(), bonds = model.bonds.size();
  stateFields(r, s);
  auto loads = r.value<LoadRecorder::Record>();
  auto pairs = r.value<UnbondedPairs::Record>();
  expectSize(s.position, n, "positions", path);
  expectSize(s.velocity, n, "velocities", path);
  expectSize(s.force, n, "forces", path);
  expectSize(s.brokenCount, n, "broken counts", path);
  expectSize(s.stretchLimit, n, "stretch limits", path);
  expectSize(s.work.previousPosition, n, "previous positions", path);
  expectSize(s.broken, bonds, "broken flags", path);
  expectSize(s.plasticSet, model.material.hasPlasticSets() ? bonds : 0, "plastic sets", path);
  expectSize(s.panelEntry, hasCrushingBody(model) ? n : 0, "panel entries", path);
  for (const PanelEntry& e : s.panelEntry) {
    if (e.body >= static_cast<std::int32_t>(model.bodies.size())) {
      expectSize(s.panelEntry, 0, "panel entries", path);
    }
  }
  if (!pairs.at.empty()) {
    expectSize(pairs.at, n, "unbonded-pair positions", path);
    expectSize(pairs.listed, n, "unbonded-pair flags", path);
  }
  for (const UnbondedPairs::Pair& p : pairs.pairs) {
    if (p.i >= n || p.j >= n) expectSize(pairs.pairs, 0, "unbonded pairs", path);
  }
  expectSize(loads.pending, model.bodies.size(), "bodies", path);
  s.loads.restore(std::move(loads));
  restoreUnbondedPairs(model, s, std::move(pairs));
}

[[noreturn]] void damaged(const std::string& path, const std::string& why) {
  throw InputError(path, why +
                             "; it cannot be resumed (start the run again, or resume from "
                             "a checkpoint that is whole)");
}

void writeAll(int fd, const unsigned char* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0) {
      ::close(fd);
      throw InputError(path, std::string("cannot write the checkpoint: ") + std::strerror(errno));
    }
    data += k;
    n -= static_cast<std::size_t>(k);
  }
}

}  // namespace

std::string propiceVersion() {
  return PROPICE_VERSION;
}

void writeCheckpoint(const std::string& path, const Model& model, const State& state,
                     const CheckpointRun& run) {
  Writer w;
  w.bytes.assign(kMagic, kMagic + kMagicBytes);
  w.field(kFormat);
  w.field(propiceVersion());
  w.field(model.scene.sourcePath);
  w.field(model.scene.tomlText);
  w.field(std::int32_t{run.threads});
  w.field(std::int32_t{model.bondLayout == BondLayout::Rows ? 1 : 0});
  w.field(run.options.dump());
  writeState(w, state);
  const std::uint64_t length = w.bytes.size();
  const std::uint64_t checksum = fnv1a(w.bytes.data(), w.bytes.size(), kFnvBasis);
  w.field(length);
  w.field(checksum);

  const std::string part = path + ".part";
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    throw InputError(path, std::string("cannot write the checkpoint: ") + std::strerror(errno));
  }
  writeAll(fd, w.bytes.data(), w.bytes.size(), path);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw InputError(path, std::string("cannot write the checkpoint: ") + std::strerror(errno));
  }
  std::filesystem::rename(part, path);
  // The rename itself reaches the disk with the directory.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const int dir = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

Checkpoint readCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "no checkpoint here (run with --checkpoint-every SECONDS)");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.size() < kMagicBytes || std::memcmp(bytes.data(), kMagic, kMagicBytes) != 0) {
    damaged(path, "is not a propice checkpoint");
  }
  if (bytes.size() < kMagicBytes + sizeof(kFormat) + kTrailerBytes) {
    damaged(path, "the checkpoint is truncated");
  }
  const std::size_t trailer = bytes.size() - kTrailerBytes;
  {
    // The version first: a whole checkpoint of another build says so, not "damaged".
    Reader header(bytes, kMagicBytes, trailer, path);
    const auto format = header.value<std::uint32_t>();
    std::string version;
    try {
      version = header.value<std::string>();
    } catch (const InputError&) {
      damaged(path, "the checkpoint is truncated or damaged");
    }
    if (format != kFormat || version != propiceVersion()) {
      throw InputError(path, "the checkpoint was written by propice " + version + " (format " +
                                 std::to_string(format) + "); this is propice " + propiceVersion() +
                                 ", whose steps may differ: resume it with that build, or "
                                 "start the run again");
    }
  }
  std::uint64_t length = 0, checksum = 0;
  std::memcpy(&length, bytes.data() + trailer, sizeof length);
  std::memcpy(&checksum, bytes.data() + trailer + sizeof length, sizeof checksum);
  if (length != trailer) damaged(path, "the checkpoint is truncated");
  if (checksum != fnv1a(bytes.data(), trailer, kFnvBasis)) {
    damaged(path, "the checkpoint is damaged (its checksum does not match)");
  }

  Reader r(bytes, kMagicBytes, trailer, path);
  r.value<std::uint32_t>();
  r.value<std::string>();
  const auto scenePath = r.value<std::string>();
  const auto sceneToml = r.value<std::string>();
  Checkpoint c;
  c.run.threads = r.value<std::int32_t>();
  const auto layout = r.value<std::int32_t>();
  if (layout != 0 && layout != 1) damaged(path, "the checkpoint's bond layout is damaged");
  c.run.layout = layout == 1 ? BondLayout::Rows : BondLayout::Best;
  try {
    c.run.options = nlohmann::json::parse(r.value<std::string>());
  } catch (const nlohmann::json::exception&) {
    damaged(path, "the checkpoint's run options are damaged");
  }
  // The scene as run, read as its own file was (relative geometry paths from its folder).
  c.model = buildModel(parseScene(sceneToml, scenePath), c.run.layout);
  c.state = makeInitialState(*c.model);
  readState(r, *c.model, c.state, path);
  if (r.at() != trailer) damaged(path, "the checkpoint has bytes past its state");
  return c;
}

}  // namespace propice
