// Splitting a fuzz input into its parts (input_parts.hpp).
#include "tests/fuzz/input_parts.hpp"

namespace propice::fuzz {

InputParts splitInput(const std::string& input) {
  InputParts parts;
  std::string* into = &parts.scene;
  bool overrides = false;
  std::size_t begin = 0;
  while (begin < input.size()) {
    std::size_t end = input.find('\n', begin);
    if (end == std::string::npos) end = input.size();
    const std::string line = input.substr(begin, end - begin);
    begin = end + 1;
    if (line == "%% scene" || line == "%% geometry" || line == "%% set") {
      overrides = line == "%% set";
      into = line == "%% scene" ? &parts.scene : &parts.geometry;
      continue;
    }
    if (overrides) {
      if (!line.empty()) parts.overrides.push_back(line);
    } else {
      into->append(line).append("\n");
    }
  }
  return parts;
}

}  // namespace propice::fuzz
