// Rigid body poses and panel meshes from the scene's body specs.
#include "core/rigid_body.hpp"

#include <cmath>
#include <numbers>

#include "core/primitives.hpp"
#include "core/propeller.hpp"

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
  // Cells of about two lattice spacings: a step's body-frame segment spans one or two cells.
  const Vec3 extent =
      body.mesh.vertices.empty() ? Vec3::Ones() : Vec3::Constant(body.boundingRadius);
  const double cell = std::max(2 * dx, extent.maxCoeff() / 64);
  body.grid = PanelGrid(body.mesh, cell);
  return body;
}

}  // namespace propice
