// Demo scene: geometry and fields are made up, only their layout follows the milling scene.
#include "render/demo_scene.hpp"

#include <cmath>
#include <numbers>

namespace propice {
namespace {

constexpr double kRadius = 0.15;      // propeller radius [m]
constexpr double kRevPerSecond = 15;  // n [rev/s]

// Adds a box with corners transformed by `place`, each face split into nu x nv quads.
template <class Place>
void addBox(PanelMesh& mesh, const Vec3& lo, const Vec3& hi, int n, int group, Place place) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = static_cast<int>(mesh.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[v] = lo[v] + (hi[v] - lo[v]) * j / n;
          mesh.vertices.push_back(place(p));
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = base + j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
          // Counter-clockwise seen from outside: (u, v, axis) is right-handed.
          if (side) {
            mesh.quads.push_back({a, b, c, d});
          } else {
            mesh.quads.push_back({a, d, c, b});
          }
          mesh.group.push_back(group);
        }
    }
}

PanelMesh propellerMesh() {
  PanelMesh mesh;
  const double hubRadius = 0.03, hubLength = 0.07;
  // Hub: a panelled cylinder along x with flat caps.
  const int around = 24;
  const int hubBase = 0;
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < around; ++k) {
      const double a = 2 * std::numbers::pi * k / around;
      mesh.vertices.emplace_back((side ? 0.5 : -0.5) * hubLength, hubRadius * std::cos(a),
                                 hubRadius * std::sin(a));
    }
  const int hubGroup = 3;
  for (int k = 0; k < around; ++k) {
    const int k1 = (k + 1) % around;
    mesh.quads.push_back({hubBase + k, hubBase + k1, hubBase + around + k1, hubBase + around + k});
    mesh.group.push_back(hubGroup);
  }
  mesh.vertices.emplace_back(-0.5 * hubLength, 0, 0);
  mesh.vertices.emplace_back(0.5 * hubLength, 0, 0);
  const int c0 = static_cast<int>(mesh.vertices.size()) - 2, c1 = c0 + 1;
  for (int k = 0; k < around; ++k) {
    const int k1 = (k + 1) % around;
    mesh.quads.push_back({c0, k1, k, k});
    mesh.group.push_back(hubGroup);
    mesh.quads.push_back({c1, around + k, around + k1, around + k1});
    mesh.group.push_back(hubGroup);
  }
  // Blades: thin plates from the hub to R, pitched 35 degrees, at 120 degree spacing.
  for (int blade = 0; blade < 3; ++blade) {
    const double phi = 2 * std::numbers::pi * blade / 3;
    const double pitch = 35 * std::numbers::pi / 180;
    addBox(mesh, Vec3(-0.004, -0.03, 0.9 * hubRadius), Vec3(0.004, 0.03, kRadius), 6, blade,
           [&](const Vec3& p) {
             // Pitch about the blade's span axis (z), then place the blade at angle phi.
             const Vec3 q(p.x() * std::cos(pitch) - p.y() * std::sin(pitch),
                          p.x() * std::sin(pitch) + p.y() * std::cos(pitch), p.z());
             return Vec3(q.x(), q.y() * std::cos(phi) - q.z() * std::sin(phi),
                         q.y() * std::sin(phi) + q.z() * std::cos(phi));
           });
  }
  mesh.groupNames = {"blade 0", "blade 1", "blade 2", "hub"};
  return mesh;
}

}  // namespace

DemoScene makeDemoScene(std::size_t particles, double angle_rad) {
  DemoScene demo;
  demo.propeller = propellerMesh();
  Snapshot& s = demo.snapshot;
  s.time_s = angle_rad / (2 * std::numbers::pi * kRevPerSecond);
  s.dt_s = 7e-7;
  s.step = static_cast<std::uint64_t>(s.time_s / s.dt_s);
  BodyPose pose;
  pose.rotation = Eigen::AngleAxisd(angle_rad, Vec3::UnitX()).toRotationMatrix();
  s.bodyPoses.push_back(pose);

  // Ice block at the top of the disk, its front face cut by the blades to depth h.
  const Vec3 lo(-0.01, -0.08, kRadius - 0.03), hi(0.11, 0.08, kRadius + 0.07);
  const Vec3 size = hi - lo;
  // The milled notch removes particles: size dx so that about `particles` remain.
  const double target = static_cast<double>(std::max<std::size_t>(particles, 8));
  auto fill = [&](double dx) {
    s.positions.clear();
    s.damage.clear();
    s.speed.clear();
    s.detached.clear();
    const int nx = std::max(2, static_cast<int>(size.x() / dx));
    const int ny = std::max(2, static_cast<int>(size.y() / dx));
    const int nz = std::max(2, static_cast<int>(size.z() / dx));
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          Vec3 p = lo + dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
          const double r = std::hypot(p.y(), p.z());
          // Damage falls off with the distance into the block from the swept disk (|x| < 0.035,
          // r < R); particles inside the swept region are fragments flung sideways.
          const double inX = std::max(0.0, p.x() - 0.035);
          const double inR = std::max(0.0, r - kRadius);
          const double depth = std::hypot(inX, inR);
          float damage = static_cast<float>(std::clamp(1.0 - depth / 0.03, 0.0, 1.0));
          damage = damage * damage;
          std::uint8_t detached = 0;
          if (p.x() < 0.035 && r < kRadius) {
            if ((i * 7 + j * 13 + k * 3) % 9 != 0) continue;  // milled away
            detached = 1;
            damage = 1;
            p.x() -= 0.01 + 0.02 * ((i + j) % 3);
            p.y() += 0.01 * ((j % 5) - 2);
          }
          s.positions.insert(
              s.positions.end(),
              {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
          s.damage.push_back(damage);
          s.speed.push_back(detached ? 8.0f : 1.0f);
          s.detached.push_back(detached);
        }
  };
  double dx = std::cbrt(size.prod() / target);
  fill(dx);
  fill(dx * std::cbrt(static_cast<double>(s.damage.size()) / target));
  s.stats.particles = s.damage.size();
  s.stats.bonds = s.damage.size() * 61;
  s.stats.brokenBondFraction = 0.031;
  s.stats.stepsPerSecond = 812;

  const double interval = 1e-4;  // load sampling interval [s]
  for (double t = 0; t <= s.time_s + 1e-12; t += interval)
    s.loadHistory.push_back(demoLoadSample(t));
  return demo;
}

LoadSample demoLoadSample(double t) {
  // Thrust and torque pulsing at the blade frequency 3n, ramping up over the first ~2 ms.
  LoadSample sample;
  sample.time_s = t;
  BodyLoad load;
  load.angle_rad = 2 * std::numbers::pi * kRevPerSecond * t;
  const double pulse = std::max(0.0, std::sin(3 * load.angle_rad));
  const double ramp = 1 - std::exp(-t / 0.002);
  load.total.force = Vec3(-(150 + 900 * pulse) * ramp, 40 * pulse, -60 * pulse);
  load.total.moment = Vec3(-(20 + 110 * pulse) * ramp, 3 * pulse, 2 * pulse);
  sample.bodies.push_back(load);
  return sample;
}

}  // namespace propice
