// The ice block's particles: a simple cubic lattice filling the block (box or cylinder).
#pragma once
#include <vector>

#include "core/scene.hpp"

namespace propice {

// Reference positions [m], ordered so that nearby particles are nearby in memory
// (x fastest within z-y slabs of cells), which the bond loop's cache behaviour needs.
std::vector<Vec3> makeLattice(const IceSpec& ice);

}  // namespace propice
