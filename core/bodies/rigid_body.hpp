// RigidBody: a body's fixed data (panels, broad phase, prescribed motion) and its pose at
// any time. Bodies are kinematic: their motion is given, the ice pushes back on them only
// through the reported loads.
#pragma once
#include <string>
#include <vector>

#include "core/bodies/body_pose.hpp"
#include "core/bodies/panel_grid.hpp"
#include "core/bodies/panels.hpp"
#include "core/scene/scene.hpp"

namespace propice {

struct RigidBody {
  BodySpec spec;
  PanelMesh mesh;                     // body frame: spin axis +x, centre at the origin
  PanelGrid grid;                     // broad phase in the body frame
  Mat3 axisFrame = Mat3::Identity();  // rotates body +x onto spec.axis
  double boundingRadius = 0;          // [m], body frame, about the centre
  // One bounding sphere per panel group (mesh.groupNames order), body frame, for the contact
  // culling (spec.groupCulling): every panel of a group lies inside its sphere.
  struct Sphere {
    Vec3 center = Vec3::Zero();  // [m]
    double radius = 0;           // [m]
  };
  std::vector<Sphere> groupSpheres;
  // The bounding cylinder about the spin axis (body +x), the same in the world frame since the
  // body turns about that axis: every vertex has axialMin <= x <= axialMax and y^2 + z^2 <=
  // radialMax^2 [m]. A propeller's blades span its disk but little of its shaft, so the
  // cylinder holds far less of a block than the bounding sphere does.
  double axialMin = 0, axialMax = 0, radialMax = 0;
  // True when world point p lies within `margin` of that cylinder, the body at `pose`.
  bool nearCylinder(const BodyPose& pose, const Vec3& p, double margin) const;
  // True when segment a -> b (body frame) comes within `margin` of some group's sphere.
  bool segmentNearGroups(const Vec3& a, const Vec3& b, double margin) const;

  double angleAt(double t) const;   // [rad] about the spin axis
  BodyPose poseAt(double t) const;  // world = R body + c
  Vec3 angularVelocity() const;     // [rad/s], world
  // Velocity of the body's material point at world position p [m/s].
  Vec3 velocityAt(const Vec3& p, double t) const;
};

RigidBody makeRigidBody(const BodySpec& spec, double dx);

}  // namespace propice
