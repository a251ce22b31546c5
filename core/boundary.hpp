// Boundary and initial conditions: which particles are held (moved at the feed velocity,
// like the ice sheet behind the block's far face) and the velocities at t = 0.
#pragma once
#include <cstdint>
#include <vector>

#include "core/scene.hpp"

namespace propice {

// 1 for particles within the held layer (default depth: one horizon) of the held face.
std::vector<std::uint8_t> heldParticles(const BoundarySpec& boundary,
                                        const std::vector<Vec3>& reference, double horizon);

// Initial velocity of each particle: the ice's initial velocity, the feed velocity on the
// whole block when asked (so the block arrives as a rigid body, not as a wave), and an
// optional Gaussian pulse.
std::vector<Vec3> initialVelocities(const Scene& scene, const std::vector<Vec3>& reference,
                                    const std::vector<std::uint8_t>& held);

// The velocity every particle has while the ice moves as one rigid body: the feed velocity
// when the whole block is fed, else the ice's initial velocity.
Vec3 rigidVelocity(const Scene& scene);

}  // namespace propice
