// Strict typed reading of TOML tables with user-facing error messages.
#include "core/scene/toml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/base/errors.hpp"

namespace propice {

namespace {
std::string joinKeys(const std::set<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) {
    if (!out.empty()) out.append(", ");
    out.append(k);
  }
  return out;
}
std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

TableReader::TableReader(const toml::table& table, std::string file, std::string prefix)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

bool TableReader::has(const std::string& key) const {
  return table_.contains(key);
}

const toml::node* TableReader::node(const std::string& key) {
  asked_.insert(key);
  return table_.get(key);
}

std::string TableReader::where(const std::string& key) const {
  std::string out = file_;
  if (const toml::node* n = table_.get(key); n && n->source().begin.line > 0) {
    out += ":" + std::to_string(n->source().begin.line);
  } else if (n) {
    out += " (--set)";
  }
  return out + ": " + prefix_ + key;
}

void TableReader::fail(const std::string& key, const std::string& problem) const {
  throw InputError(where(key), problem);
}

double TableReader::number(const std::string& key, std::optional<double> fallback, double min,
                           double max, bool minExclusive) {
  auto value = optionalNumber(key, min, max, minExclusive);
  if (value) return *value;
  if (!fallback)
    fail(key, "is required (a number in " + formatNumber(min) + " .. " + formatNumber(max) + ")");
  return *fallback;
}

std::optional<double> TableReader::optionalNumber(const std::string& key, double min, double max,
                                                  bool minExclusive) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  std::optional<double> v = n->value<double>();
  if (!v || !(n->is_floating_point() || n->is_integer())) fail(key, "must be a number");
  const bool belowMin = minExclusive ? !(*v > min) : !(*v >= min);
  if (!std::isfinite(*v) || belowMin || *v > max) {
    fail(key, "is " + formatNumber(*v) + ", allowed " + (minExclusive ? "(" : "[") +
                  formatNumber(min) + ", " + formatNumber(max) + "]");
  }
  return v;
}

long TableReader::integer(const std::string& key, std::optional<long> fallback, long min,
                          long max) {
  const toml::node* n = node(key);
  if (!n) {
    if (!fallback) fail(key, "is required (an integer)");
    return *fallback;
  }
  if (!n->is_integer()) fail(key, "must be an integer");
  long v = static_cast<long>(*n->value<int64_t>());
  if (v < min || v > max) {
    fail(key, "is " + std::to_string(v) + ", allowed " + std::to_string(min) + " .. " +
                  std::to_string(max));
  }
  return v;
}

bool TableReader::boolean(const std::string& key, std::optional<bool> fallback) {
  const toml::node* n = node(key);
  if (!n) {
    if (!fallback) fail(key, "is required (true or false)");
    return *fallback;
  }
  if (!n->is_boolean()) fail(key, "must be true or false");
  return *n->value<bool>();
}

std::string TableReader::string(const std::string& key, std::optional<std::string> fallback,
                                const std::vector<std::string>& allowed) {
  const toml::node* n = node(key);
  std::string v;
  if (!n) {
    if (!fallback) fail(key, "is required (a string)");
    v = *fallback;
  } else {
    if (!n->is_string()) fail(key, "must be a string");
    v = *n->value<std::string>();
  }
  checkAllowed(key, v, allowed);
  return v;
}

Vec3 TableReader::vec3(const std::string& key, std::optional<Vec3> fallback) {
  const toml::node* n = node(key);
  if (!n) {
    if (!fallback) fail(key, "is required (an array of 3 numbers)");
    return *fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "must be an array of 3 numbers [x, y, z]");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    auto v = (*a)[static_cast<std::size_t>(i)].value<double>();
    if (!v || !std::isfinite(*v)) fail(key, "must be an array of 3 finite numbers [x, y, z]");
    // Positions, sizes and velocities of a scene in m and m/s: a component beyond this is a
    // typo, and one of 1e85 m overflowed the cell lists' integer coordinates.
    if (std::abs(*v) > kVec3Magnitude) {
      fail(key, "must be an array of 3 numbers of magnitude at most 1e6 [x, y, z]");
    }
    out[i] = *v;
  }
  return out;
}

void TableReader::checkAllowed(const std::string& key, const std::string& value,
                               const std::vector<std::string>& allowed) const {
  if (allowed.empty()) return;
  bool ok = false;
  for (const auto& a : allowed) ok = ok || a == value;
  if (ok) return;
  std::string list;
  for (const auto& a : allowed) {
    if (!list.empty()) list.append(", ");
    list.append("\"").append(a).append("\"");
  }
  fail(key, "is \"" + value + "\", allowed: " + list);
}

std::vector<std::string> TableReader::stringArray(const std::string& key,
                                                  const std::vector<std::string>& allowed) {
  const toml::node* n = node(key);
  if (!n) return {};
  const toml::array* a = n->as_array();
  if (!a) fail(key, "must be an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    auto v = e.value<std::string>();
    if (!v) fail(key, "must hold only strings");
    checkAllowed(key, *v, allowed);
    for (const auto& earlier : out) {
      if (earlier == *v) fail(key, "names \"" + *v + "\" twice");
    }
    out.push_back(*v);
  }
  return out;
}

std::vector<double> TableReader::numberArray(const std::string& key, bool required) {
  const toml::node* n = node(key);
  if (!n) {
    if (required) fail(key, "is required (an array of numbers)");
    return {};
  }
  const toml::array* a = n->as_array();
  if (!a) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    auto v = e.value<double>();
    if (!v || !std::isfinite(*v)) fail(key, "must hold only finite numbers");
    out.push_back(*v);
  }
  return out;
}

std::optional<TableReader> TableReader::table(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "must be a table [" + prefix_ + key + "]");
  return TableReader(*n->as_table(), file_, prefix_ + key + ".");
}

void TableReader::finish() const {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (!asked_.count(key)) {
      throw InputError(where(key), "unknown key; allowed here: " + joinKeys(asked_));
    }
  }
}

toml::table parseTomlText(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(file + ":" + std::to_string(b.line) + ":" + std::to_string(b.column),
                     std::string(e.description()));
  }
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file");
  // Read up to the limit and one byte more, so that a device without end (/dev/zero named as
  // a geometry file) is refused instead of filling the memory.
  std::string text;
  char chunk[65536];
  while (text.size() <= kLargestTextFileBytes && in.read(chunk, sizeof chunk).gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > kLargestTextFileBytes) {
    throw InputError(path, "is larger than " + std::to_string(kLargestTextFileBytes >> 20) +
                               " MB; a scene or geometry file is a few kB");
  }
  return text;
}

}  // namespace propice
