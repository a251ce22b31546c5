// TableReader: strict, typed reading of one TOML table. Every key read is remembered, so
// finish() can name any key nobody asked for, together with the allowed ones. All errors are
// InputError with "file:line: key" and the allowed range. Shared by scene and geometry files.
#pragma once
#include <toml++/toml.h>

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/vec3.hpp"

namespace propice {

class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix);

  bool has(const std::string& key) const;
  double number(const std::string& key, std::optional<double> fallback, double min, double max,
                bool minExclusive = false);
  std::optional<double> optionalNumber(const std::string& key, double min, double max,
                                       bool minExclusive = false);
  long integer(const std::string& key, std::optional<long> fallback, long min, long max);
  bool boolean(const std::string& key, std::optional<bool> fallback);
  std::string string(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed = {});
  // An array of 3 finite numbers, each of magnitude at most kVec3Magnitude.
  Vec3 vec3(const std::string& key, std::optional<Vec3> fallback);
  static constexpr double kVec3Magnitude = 1e6;
  // An array of strings, each one of `allowed`, none twice; empty when the key is absent.
  std::vector<std::string> stringArray(const std::string& key,
                                       const std::vector<std::string>& allowed);
  std::vector<double> numberArray(const std::string& key, bool required);
  // A sub-table; the returned reader shares this file and extends the key prefix.
  std::optional<TableReader> table(const std::string& key);
  // Throws for the first key in the table that no call asked for.
  void finish() const;

  // "file:line: prefix.key" for messages about a value already read.
  std::string where(const std::string& key) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* node(const std::string& key);
  void checkAllowed(const std::string& key, const std::string& value,
                    const std::vector<std::string>& allowed) const;
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  const toml::table& table_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> asked_;
};

// Parses TOML text; a syntax error becomes InputError "file:line:column: description".
toml::table parseTomlText(const std::string& text, const std::string& file);
// The whole file; throws InputError when it cannot be opened or holds more than this.
constexpr std::size_t kLargestTextFileBytes = std::size_t{16} << 20;
std::string readTextFile(const std::string& path);

}  // namespace propice
