// The fuzz input's layout: a scene file, a propeller geometry file and `--set` lines in one
// text, each part after a marker line ("%% scene", "%% geometry", "%% set"; text before the
// first marker is the scene). The seed corpus (seed_corpus.cmake) writes the same layout.
#pragma once
#include <string>
#include <vector>

namespace propice::fuzz {

struct InputParts {
  std::string scene;
  std::string geometry;
  std::vector<std::string> overrides;  // one per line of the "%% set" part, blank lines skipped
};

InputParts splitInput(const std::string& input);

}  // namespace propice::fuzz
