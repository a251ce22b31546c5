// Rigid body poses and panel meshes from the scene's body specs.
#include "core/bodies/rigid_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/bodies/primitives.hpp"
#include "core/bodies/propeller.hpp"

namespace propice {

double RigidBody::angleAt(double t) const {
  return spec.initialAngle + 2 * std::numbers::pi * spec.rotationRate * t;
}

BodyPose RigidBody::poseAt(double t) const {
  BodyPose pose;
  pose.rotation = Eigen::AngleAxisd(angleAt(t), spec.axis).toRotationMatrix() * axisFrame;
  pose.translation = spec.center + spec.velocity * t;
  return pose;
}

Vec3 RigidBody::angularVelocity() const {
  return 2 * std::numbers::pi * spec.rotationRate * spec.axis;
}

Vec3 RigidBody::velocityAt(const Vec3& p, double t) const {
  return spec.velocity + angularVelocity().cross(p - (spec.center + spec.velocity * t));
}

bool RigidBody::segmentNearGroups(const Vec3& a, const Vec3& b, double margin) const {
  const Vec3 d = b - a;
  const double length2 = d.squaredNorm();
  for (const Sphere& s : groupSpheres) {
    // Closest point of the segment to the sphere's centre.
    const double t = length2 > 0 ? std::clamp((s.center - a).dot(d) / length2, 0.0, 1.0) : 0.0;
    const double reach = s.radius + margin;
    if ((a + t * d - s.center).squaredNorm() <= reach * reach) return true;
  }
  return false;
}

bool RigidBody::nearCylinder(const BodyPose& pose, const Vec3& p, double margin) const {
  const Vec3 offset = p - pose.translation;
  const Vec3 axis = pose.rotation.col(0);  // body +x in the world
  const double axial = offset.dot(axis);
  if (axial < axialMin - margin || axial > axialMax + margin) return false;
  const double reach = radialMax + margin;
  return (offset - axial * axis).squaredNorm() <= reach * reach;
}

namespace {

// Bounding spheres of the panel groups: centre of each group's vertex box, radius to its
// farthest vertex, widened by a relative 1e-9 against round-off.
std::vector<RigidBody::Sphere> groupBoundingSpheres(const PanelMesh& mesh) {
  int groups = static_cast<int>(mesh.groupNames.size());
  for (int g : mesh.group) groups = std::max(groups, g + 1);
  std::vector<Vec3> lo(static_cast<std::size_t>(groups), Vec3::Constant(HUGE_VAL));
  std::vector<Vec3> hi(static_cast<std::size_t>(groups), Vec3::Constant(-HUGE_VAL));
  for (std::size_t k = 0; k < mesh.panelCount(); ++k) {
    const auto g = static_cast<std::size_t>(mesh.group[k]);
    for (int v : mesh.quads[k]) {
      lo[g] = lo[g].cwiseMin(mesh.vertices[static_cast<std::size_t>(v)]);
      hi[g] = hi[g].cwiseMax(mesh.vertices[static_cast<std::size_t>(v)]);
    }
  }
  std::vector<RigidBody::Sphere> spheres;
  for (std::size_t g = 0; g < static_cast<std::size_t>(groups); ++g) {
    if (!(lo[g].x() <= hi[g].x())) continue;  // a group without panels
    RigidBody::Sphere s;
    s.center = 0.5 * (lo[g] + hi[g]);
    for (std::size_t k = 0; k < mesh.panelCount(); ++k) {
      if (static_cast<std::size_t>(mesh.group[k]) != g) continue;
      for (int v : mesh.quads[k]) {
        s.radius =
            std::max(s.radius, (mesh.vertices[static_cast<std::size_t>(v)] - s.center).norm());
      }
    }
    s.radius = s.radius * (1 + 1e-9) + 1e-12;
    spheres.push_back(s);
  }
  return spheres;
}

// The mean over the panels of the longest edge of their bounding boxes [m].
double meanPanelExtent(const PanelMesh& mesh) {
  if (mesh.quads.empty()) return 0;
  double sum = 0;
  for (const auto& q : mesh.quads) {
    Vec3 lo = mesh.vertices[static_cast<std::size_t>(q[0])], hi = lo;
    for (int v : q) {
      lo = lo.cwiseMin(mesh.vertices[static_cast<std::size_t>(v)]);
      hi = hi.cwiseMax(mesh.vertices[static_cast<std::size_t>(v)]);
    }
    sum += (hi - lo).maxCoeff();
  }
  return sum / static_cast<double>(mesh.quads.size());
}

}  // namespace

RigidBody makeRigidBody(const BodySpec& spec, double dx) {
  RigidBody body;
  body.spec = spec;
  switch (spec.shape) {
    case BodyShape::Propeller: {
      const PropellerGeometry g = loadPropellerGeometry(spec.geometryFile);
      body.mesh = buildPropellerMesh(g, spec.radialPanels, spec.chordwisePanels);
      break;
    }
    case BodyShape::Sphere:
      body.mesh = sphereMesh(spec.radius, spec.resolution);
      break;
    case BodyShape::Box:
      body.mesh = boxMesh(spec.boxSize, spec.resolution);
      break;
    case BodyShape::Cylinder:
      body.mesh = cylinderMesh(spec.radius, spec.length, spec.resolution);
      break;
  }
  body.mesh.computeDerived();
  body.axisFrame = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), spec.axis).toRotationMatrix();
  body.boundingRadius = body.mesh.boundingRadius();
  body.groupSpheres = groupBoundingSpheres(body.mesh);
  if (!body.mesh.vertices.empty()) {
    body.axialMin = HUGE_VAL;
    body.axialMax = -HUGE_VAL;
    double radial2 = 0;
    for (const Vec3& v : body.mesh.vertices) {
      body.axialMin = std::min(body.axialMin, v.x());
      body.axialMax = std::max(body.axialMax, v.x());
      radial2 = std::max(radial2, v.y() * v.y() + v.z() * v.z());
    }
    // Widened by a relative 1e-9 against round-off, as the group spheres are.
    const double slack = 1e-9 * body.boundingRadius;
    body.axialMin -= slack;
    body.axialMax += slack;
    body.radialMax = std::sqrt(radial2) + slack;
  }
  // Cells of about two lattice spacings: a step's body-frame segment spans one or two cells.
  // Not much below the panels' size either: a large body of coarse panels (a sphere of 5 m
  // in 32 x 16 panels, at R / 64) put each triangle in a thousand cells, and the grid took
  // 12 s to build under the sanitizers; at a quarter of the mean panel extent a triangle
  // spans some 4^3 cells. The floor applies only to panels more than 8 dx across: none of
  // the shipped scenes' (docs/reliability.md).
  const Vec3 extent =
      body.mesh.vertices.empty() ? Vec3::Ones() : Vec3::Constant(body.boundingRadius);
  const double cell = std::max({2 * dx, extent.maxCoeff() / 64, 0.25 * meanPanelExtent(body.mesh)});
  body.grid = PanelGrid(body.mesh, cell);
  return body;
}

}  // namespace propice
