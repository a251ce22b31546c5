// Continuous and end-of-step contact detection and the momentum-exchange contact force.
#include "core/physics/contact.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>

namespace propice {

namespace {

struct ContactEvent {
  std::uint32_t particle;
  int group;
  Vec3 impulse;  // on the ice [N s]
  Vec3 point;    // world contact point [m]
};

// Velocity after contact: the normal part of the velocity relative to the surface is
// removed when it points inward, by at most `normalLimit` (a crushing body's impulse limit over
// the particle's mass); Coulomb friction takes up to mu |dv_n| of the tangential.
Vec3 contactVelocity(const Vec3& v, const Vec3& surfaceVelocity, const Vec3& n, double friction,
                     double normalLimit = std::numeric_limits<double>::infinity()) {
  const Vec3 rel = v - surfaceVelocity;
  const double vn = rel.dot(n);
  if (vn >= 0) return v;
  const double dvn = std::min(-vn, normalLimit);
  Vec3 out = v + dvn * n;
  if (friction > 0) {
    const Vec3 vt = rel - vn * n;
    const double speed = vt.norm();
    if (speed > 0) out -= std::min(speed, friction * dvn) / speed * vt;
  }
  return out;
}

// A stretch limit every bond exceeds: a particle crushed through loses all its bonds at the
// next force evaluation, through the bond passes' own test (so each layout and instruction set
// breaks them the same way, and their elastic energy is booked as fracture). Within float.
constexpr double kCrushedThroughStretchLimit = -1e30;

}  // namespace

bool hasCrushingBody(const Model& model) {
  return std::any_of(model.bodies.begin(), model.bodies.end(),
                     [](const RigidBody& b) { return b.spec.crushingPressure.has_value(); });
}

ContactStepStats resolveContacts(const Model& model, State& state, double t_s, double dt_s) {
  ContactStepStats stats;
  const std::size_t n = model.particleCount();
  const double offset = 1e-4 * model.material.dx;  // keeps a resolved particle outside
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const RigidBody& body = model.bodies[b];
    if (body.spec.indenterStiffness) continue;
    const BodyPose before = body.poseAt(t_s);
    const BodyPose after = body.poseAt(t_s + dt_s);
    const bool continuous = body.spec.detection == ContactDetection::Continuous;
    const double reach = body.boundingRadius;
    // With the culling on, the bounding cylinder's test follows the sphere's: the body-frame
    // segment of the step is at most the particle's travel, the body's own and the turn of
    // the body about its axis (|omega| dt times the start point's distance from the centre)
    // long, and a segment that meets the cylinder ends within that distance of it. The
    // sphere's test is about the pose at the step's end, as the grid's entry test is.
    const double bodyTravel = (after.translation - before.translation).norm();
    const double turn = body.angularVelocity().norm() * dt_s;
    const bool culled = body.spec.groupCulling && !body.groupSpheres.empty();
    const int threads = omp_get_max_threads();
    std::vector<std::vector<ContactEvent>> events(static_cast<std::size_t>(threads));
    std::size_t candidates = 0;
    // Energy: the work of the impulses (J . v_surface), the work of the placement on the
    // surface, and the kinetic energy the particles gained; impulse work minus kinetic gain is
    // the contact's loss. The placement's work is half of -F . displacement (F of the last
    // evaluation): in a step of sustained contact the velocity Verlet drift carries the particle
    // a = F dt / m deep into the surface, the projection takes back the kinetic energy m a^2 / 2
    // the half kicks gave it (booked as loss), and the discrete energy is otherwise unchanged,
    // so the placement puts in m a^2 / 2 = F . d / 2, not F . d. Measured: the ledger then closes
    // to 1 % at dt and dt / 2 on the milling scene, against 13 % and 7 % with F . d
    // (docs/milling-physics.md, "Energy balance").
    double impulseWork = 0, placementWork = 0, kineticGain = 0;
    const double mass = model.particleMass;
    // A crushing body (docs/milling-physics.md, "Crushing at the panels"): a particle that has
    // entered its surface gets at most p_c dx^2 dt of normal impulse a step, its face's share
    // of the crushing pressure, and is not put back on the surface. Where the body moves into
    // the ice faster than that can push it, the face crushes through the particle; once the
    // face is a particle's thickness (dx) past its entry point, it is crushed through: its
    // bonds break, and it is crushed ice that the body passes. A layer dx deep is then in
    // contact, one particle a column, so the face carries p_c whatever dx, and each particle
    // crushed costs about p_c dx^3: a crushing energy per volume of p_c.
    const bool crushes = body.spec.crushingPressure.has_value();
    const double dx = model.material.dx;
    const double crushLimit = crushes ? *body.spec.crushingPressure * dx * dx * dt_s / mass : 0;
    const int bodyIndex = static_cast<int>(b);
    double crushWork = 0, crushGain = 0;
    std::size_t crushedThrough = 0;
#pragma omp parallel num_threads(threads) reduction(+ : candidates, impulseWork, placementWork, \
                                                        kineticGain, crushWork, crushGain,      \
                                                        crushedThrough)
    {
      auto& mine = events[static_cast<std::size_t>(omp_get_thread_num())];
      // The capped impulse of a crushing body on particle i at world point x, across the
      // entered panel's plane (body-frame normal).
      const auto crush = [&](std::size_t i, const Vec3& x, const Vec3& normal, int group) {
        const Vec3 vBefore = state.velocity[i];
        const Vec3 surfaceVelocity = body.velocityAt(x, t_s + dt_s);
        const Vec3 vAfter = contactVelocity(vBefore, surfaceVelocity, after.rotation * normal,
                                            body.spec.friction, crushLimit);
        if (vAfter == vBefore) return;
        const Vec3 impulse = mass * (vAfter - vBefore);
        crushWork += impulse.dot(surfaceVelocity);
        // The kinetic energy the impulse gives, at the full step where the ledger counts it:
        // the half kick that follows adds F dt / 2m to both velocities, so the gain has the
        // cross term J . F dt / 2m (F of the last evaluation). Under sustained crushing the
        // bonds push back with F = -J / dt, and the term is -J^2 / 2m an event: without it the
        // ledger lost p_c dt / (2 rho dx v) of the work, 3.3 % on the plate test.
        crushGain += 0.5 * mass * (vAfter.squaredNorm() - vBefore.squaredNorm()) +
                     0.5 * dt_s / mass * impulse.dot(state.force[i]);
        state.velocity[i] = vAfter;
        mine.push_back({static_cast<std::uint32_t>(i), group, impulse, x});
      };
      // Past a particle's thickness the face has crushed through it.
      const auto crushThrough = [&](std::size_t i) {
        state.panelEntry[i] = PanelEntry{};
        state.stretchLimit[i] = kCrushedThroughStretchLimit;
        ++crushedThrough;
      };
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        if (model.held[i]) continue;
        const Vec3& xNew = state.position[i];
        const Vec3& xOld = state.work.previousPosition[i];
        if (crushes && state.panelEntry[i].body == bodyIndex) {
          PanelEntry& entry = state.panelEntry[i];
          const Vec3 yNew = after.rotation.transpose() * (xNew - after.translation);
          const Vec3 yOld = before.rotation.transpose() * (xOld - before.translation);
          // Out through a face (backed out, or through a part of the body thinner than dx).
          if (body.grid.firstExit(yOld, yNew).hit) {
            entry = PanelEntry{};
            continue;
          }
          const double depth = (entry.point - yNew).dot(entry.normal);
          if (depth <= 0) {
            entry = PanelEntry{};
          } else if (depth >= dx) {
            crushThrough(i);
          } else {
            crush(i, xNew, entry.normal, entry.group);
          }
          continue;
        }
        // Swept-volume culling: only particles that can touch the body this step.
        const double travel = (xNew - xOld).norm();
        if ((xNew - after.translation).norm() > reach + travel + offset) continue;
        ++candidates;
        const double near = travel + offset + bodyTravel;
        if (culled && !body.nearCylinder(after, xNew, near + turn * (reach + near + travel))) {
          continue;
        }
        const Vec3 yNew = after.rotation.transpose() * (xNew - after.translation);
        SegmentHit hit;
        if (continuous) {
          const Vec3 yOld = before.rotation.transpose() * (xOld - before.translation);
          // Per-group culling: a segment that reaches no group's sphere crosses no panel.
          if (culled && !body.segmentNearGroups(yOld, yNew, 0)) continue;
          hit = body.grid.firstEntry(yOld, yNew);
        } else {
          // A point inside a closed group lies inside that group's sphere.
          if (culled && !body.segmentNearGroups(yNew, yNew, 0)) continue;
          if (body.grid.inside(yNew)) hit = body.grid.nearestSurface(yNew);
        }
        if (!hit.hit) continue;
        if (crushes) {
          const int group = body.mesh.group[hit.panel];
          state.panelEntry[i] = PanelEntry{bodyIndex, group, hit.point, hit.normal};
          if ((hit.point - yNew).dot(hit.normal) >= dx) {
            crushThrough(i);
          } else {
            crush(i, xNew, hit.normal, group);
          }
          continue;
        }
        // Back to the surface along its normal from the end point (not to the entry point):
        // the motion along the surface is kept, so position and velocity stay consistent.
        // Putting the particle back at the entry point instead loses its tangential travel
        // while its velocity keeps it, which pumps energy into the particle step by step.
        const double depth = (yNew - hit.point).dot(hit.normal);  // < 0: below the surface
        Vec3 onSurface = yNew - depth * hit.normal + offset * hit.normal;
        // On a concave part of the surface (the cambered face) the crossed panel's plane can
        // run through the body elsewhere; then the nearest surface point is the place (rare,
        // and a brute-force search over the panels).
        if (continuous && body.grid.inside(onSurface)) {
          hit = body.grid.nearestSurface(yNew);
          onSurface = hit.point + offset * hit.normal;
        }
        const Vec3 worldNormal = after.rotation * hit.normal;
        const Vec3 placed = after.rotation * onSurface + after.translation;
        const Vec3 vBefore = state.velocity[i];
        const Vec3 surfaceVelocity = body.velocityAt(placed, t_s + dt_s);
        const Vec3 vAfter =
            contactVelocity(vBefore, surfaceVelocity, worldNormal, body.spec.friction);
        const Vec3 impulse = mass * (vAfter - vBefore);
        impulseWork += impulse.dot(surfaceVelocity);
        placementWork -= 0.5 * state.force[i].dot(placed - xNew);
        kineticGain += 0.5 * mass * (vAfter.squaredNorm() - vBefore.squaredNorm());
        state.position[i] = placed;
        state.velocity[i] = vAfter;
        mine.push_back(
            {static_cast<std::uint32_t>(i), body.mesh.group[hit.panel], impulse, placed});
      }
    }
    stats.candidates += candidates;
    state.ledger.bodyWork += impulseWork;
    state.ledger.placementWork += placementWork;
    state.ledger.contactLoss += impulseWork - kineticGain;
    state.ledger.bodyWork += crushWork;
    state.ledger.panelCrushing += crushWork - crushGain;
    state.crushedThrough += crushedThrough;
    for (const auto& list : events) {
      for (const ContactEvent& e : list) {
        state.contactImpulseOnIce += e.impulse;
        state.loads.addImpulse(b, e.group, -e.impulse, e.point, after.translation);
        ++stats.events;
      }
    }
  }
  state.contactEvents += stats.events;
  return stats;
}

Wrench applyIndenterForces(const Model& model, State& state, double t_s) {
  Wrench onIce;
  for (const RigidBody& body : model.bodies) {
    if (!body.spec.indenterStiffness) continue;
    const double k = *body.spec.indenterStiffness;
    const double radius = body.spec.radius;
    const Vec3 centre = body.poseAt(t_s).translation;
    for (std::size_t i = 0; i < model.particleCount(); ++i) {
      const Vec3 d = state.position[i] - centre;
      const double r = d.norm();
      if (r >= radius || r <= 0) continue;
      // LAMMPS fix indent: K (R - r)^2 along d. With peri's mass = density, LAMMPS forces
      // are force densities, hence the particle volume here.
      const Vec3 f = (k * (radius - r) * (radius - r) / r) * d * model.material.volume;
      state.force[i] += f;
      onIce.force += f;
      onIce.moment += d.cross(f);
    }
  }
  return onIce;
}

std::size_t countParticlesInside(const Model& model, const State& state, double t_s) {
  std::size_t count = 0;
  for (const RigidBody& body : model.bodies) {
    const BodyPose pose = body.poseAt(t_s);
#pragma omp parallel for reduction(+ : count) schedule(static)
    for (std::size_t i = 0; i < model.particleCount(); ++i) {
      if ((state.position[i] - pose.translation).norm() > body.boundingRadius) continue;
      if (body.grid.inside(pose.rotation.transpose() * (state.position[i] - pose.translation))) {
        ++count;
      }
    }
  }
  return count;
}

}  // namespace propice
