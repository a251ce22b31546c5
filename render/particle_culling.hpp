// Particle culling: which particles can be seen. Interior particles of an intact solid are hidden
// by their neighbours, so only the surface layer, damaged and detached particles go to VTK.
#pragma once
#include <cstdint>
#include <vector>

namespace propice {

// Lattice spacing [m] estimated as the median nearest-neighbour distance of (a sample of) the
// particles; positions are x,y,z interleaved. Returns 0 for fewer than two particles.
double estimateLatticeSpacing(const std::vector<float>& positions);

// 1 for particles that lack at least one of their six axis neighbours at distance ~dx (within
// 0.3 dx): the surface of a lattice block of any shape. Computed once, from the reference
// configuration. When `outwardNormals` is given it receives, per particle (x,y,z interleaved),
// the unit sum of the directions of the missing neighbours (zero for interior particles): a
// face normal that lets flat points be lit like a surface.
std::vector<std::uint8_t> surfaceMask(const std::vector<float>& positions, double dx,
                                      std::vector<float>* outwardNormals = nullptr);

}  // namespace propice
