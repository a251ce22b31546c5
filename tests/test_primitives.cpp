// Tests of PanelMesh's derived data and integrals, and of the primitive shapes' meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/bodies/body_footprint.hpp"
#include "core/bodies/panels.hpp"
#include "core/bodies/primitives.hpp"
#include "core/bodies/propeller.hpp"
#include "core/bodies/rigid_body.hpp"

namespace propice {
namespace {

constexpr double kPi = std::numbers::pi;

double totalArea(const PanelMesh& m) {
  double a = 0;
  for (double x : m.area) a += x;
  return a;
}

// The vector areas of a closed surface cancel exactly, so only round-off is left: 1e-12 of
// the total area is ~1e4 times the round-off seen, and a single missing panel would show as
// ~1/panelCount (>1e-4).
void expectClosed(const PanelMesh& m) {
  EXPECT_LT(m.areaVectorSum().norm(), 1e-12 * totalArea(m));
}

// Convex shapes centred at the origin: every outward normal points away from the centre.
void expectOutwardConvex(const PanelMesh& m) {
  for (std::size_t k = 0; k < m.panelCount(); ++k) {
    ASSERT_GT(m.area[k], 0) << "panel " << k;
    EXPECT_GT(m.normal[k].dot(m.controlPoint[k]), 0) << "panel " << k;
  }
}

TEST(PanelMesh, QuadAndTriangleDerivedData) {
  PanelMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0)};
  m.quads = {{0, 1, 2, 3}, {0, 1, 2, 0}};
  m.group = {0, 0};
  m.groupNames = {"g"};
  m.computeDerived();
  EXPECT_NEAR(m.area[0], 2.0, 1e-15);
  EXPECT_NEAR((m.normal[0] - Vec3::UnitZ()).norm(), 0, 1e-15);
  EXPECT_NEAR((m.controlPoint[0] - Vec3(1, 0.5, 0)).norm(), 0, 1e-15);
  // The repeated index makes a triangle: its area, and the centroid of its three vertices.
  EXPECT_NEAR(m.area[1], 1.0, 1e-15);
  EXPECT_NEAR((m.normal[1] - Vec3::UnitZ()).norm(), 0, 1e-15);
  EXPECT_NEAR((m.controlPoint[1] - Vec3(4.0 / 3, 1.0 / 3, 0)).norm(), 0, 1e-15);
}

TEST(Primitives, SphereVolumeAndShape) {
  const double r = 0.7;
  const PanelMesh m = sphereMesh(r, 32);
  ASSERT_EQ(m.groupNames, std::vector<std::string>{"sphere"});
  expectClosed(m);
  expectOutwardConvex(m);
  const double exact = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(m.enclosedVolume(), exact, 0.01 * exact);
  // Vertices sit just outside the sphere (equal-volume polyhedron), never more than 1%.
  for (const auto& v : m.vertices) {
    EXPECT_GE(v.norm(), r * (1 - 1e-12));
    EXPECT_LE(v.norm(), 1.01 * r);
  }
  EXPECT_NEAR(totalArea(m), 4 * kPi * r * r, 0.02 * 4 * kPi * r * r);
}

TEST(Primitives, BoxIsExact) {
  const Vec3 size(1.0, 2.0, 0.5);
  const PanelMesh m = boxMesh(size, 8);
  ASSERT_EQ(m.groupNames, std::vector<std::string>{"box"});
  expectClosed(m);
  expectOutwardConvex(m);
  EXPECT_NEAR(m.enclosedVolume(), 1.0, 1e-14);
  EXPECT_NEAR(totalArea(m), 2 * (2.0 + 0.5 + 1.0), 1e-13);
  EXPECT_NEAR(m.boundingRadius(), 0.5 * size.norm(), 1e-15);
  // Normals are the six axis directions.
  for (const auto& n : m.normal) EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-15);
}

TEST(Primitives, CylinderVolumeAndShape) {
  const double r = 0.2, length = 0.5;
  const PanelMesh m = cylinderMesh(r, length, 32);
  ASSERT_EQ(m.groupNames, std::vector<std::string>{"cylinder"});
  expectClosed(m);
  expectOutwardConvex(m);
  const double exact = kPi * r * r * length;
  EXPECT_NEAR(m.enclosedVolume(), exact, 0.01 * exact);
  for (const auto& v : m.vertices) {
    EXPECT_LE(std::hypot(v.y(), v.z()), 1.01 * r);
    EXPECT_LE(std::abs(v.x()), 0.5 * length + 1e-15);
  }
}

TEST(Primitives, VolumeConvergesWithResolution) {
  // The equal-volume sphere is exact by construction; check the inscribed error it replaces
  // is what the header says, so the construction is doing real work.
  const double exact = 4.0 / 3.0 * kPi;
  const PanelMesh m = sphereMesh(1.0, 32);
  double minRadius = 1e9;
  for (const auto& v : m.vertices) minRadius = std::min(minRadius, v.norm());
  const double inscribedVolume = m.enclosedVolume() / std::pow(minRadius, 3);
  EXPECT_GT(1 - inscribedVolume / exact, 0.01);
  EXPECT_LT(1 - inscribedVolume / exact, 0.02);
}

TEST(PanelMesh, AppendOffsetsGroupsAndKeepsIntegrals) {
  PanelMesh a = boxMesh(Vec3(1, 1, 1), 2);
  const PanelMesh b = sphereMesh(0.3, 16);
  const double va = a.enclosedVolume(), vb = b.enclosedVolume();
  const std::size_t na = a.panelCount();
  a.append(b);
  ASSERT_EQ(a.groupNames, (std::vector<std::string>{"box", "sphere"}));
  EXPECT_EQ(a.panelCount(), na + b.panelCount());
  EXPECT_EQ(a.controlPoint.size(), a.panelCount());
  EXPECT_EQ(a.group[na], 1);
  EXPECT_NEAR(a.enclosedVolume(0), va, 1e-14);
  EXPECT_NEAR(a.enclosedVolume(1), vb, 1e-14);
  EXPECT_NEAR(a.enclosedVolume(), va + vb, 1e-14);
  EXPECT_LT(a.areaVectorSum(1).norm(), 1e-14);
  EXPECT_NEAR((a.controlPoint[na] - b.controlPoint[0]).norm(), 0, 1e-15);
}

// The run estimate counts a body's panels before it is built (core/bodies/body_footprint.hpp):
// the count must be the generator's, for every shape and for resolutions that round.
TEST(BodyFootprint, PanelsAreTheMeshGeneratorsCount) {
  BodySpec sphere;
  sphere.shape = BodyShape::Sphere;
  sphere.radius = 0.01;
  BodySpec box;
  box.shape = BodyShape::Box;
  box.boxSize = Vec3(0.03, 0.011, 0.007);
  BodySpec cylinder;
  cylinder.shape = BodyShape::Cylinder;
  cylinder.radius = 0.004;
  cylinder.length = 0.037;
  for (int resolution : {4, 7, 24, 33}) {
    SCOPED_TRACE(resolution);
    sphere.resolution = box.resolution = cylinder.resolution = resolution;
    EXPECT_EQ(bodyFootprint(sphere, 1e-3).panels,
              static_cast<double>(sphereMesh(0.01, resolution).panelCount()));
    EXPECT_EQ(bodyFootprint(box, 1e-3).panels,
              static_cast<double>(boxMesh(box.boxSize, resolution).panelCount()));
    EXPECT_EQ(bodyFootprint(cylinder, 1e-3).panels,
              static_cast<double>(
                  cylinderMesh(cylinder.radius, cylinder.length, resolution).panelCount()));
  }
  BodySpec propeller;
  propeller.shape = BodyShape::Propeller;
  for (const char* file : {"ice_class_4blade.toml", "dtmb4119.toml"}) {
    propeller.geometryFile = std::string(PROPICE_ASSET_DIR) + "/propellers/" + file;
    const PropellerGeometry g = loadPropellerGeometry(propeller.geometryFile);
    for (int panels : {3, 12, 17}) {
      SCOPED_TRACE(std::string(file) + " " + std::to_string(panels));
      propeller.radialPanels = propeller.chordwisePanels = panels;
      EXPECT_EQ(bodyFootprint(propeller, 1e-3).panels,
                static_cast<double>(buildPropellerMesh(g, panels, panels).panelCount()));
    }
  }
  // A cylinder far thinner than long asks for billions of panels: counted, not built.
  cylinder.radius = 1e-9;
  cylinder.length = 100;
  EXPECT_GT(bodyFootprint(cylinder, 1e-3).panels, 1e12);
}

// The contact grid's cells are not much smaller than the panels: a 5 m sphere of 32 x 16
// panels on a 2 mm lattice (cells of R / 64) listed each triangle in hundreds of cells, and
// building the grid took 12 s under the sanitizers (found by the fuzz target).
TEST(PanelGrid, ALargeCoarseBodyListsEachTriangleInFewCells) {
  BodySpec sphere;
  sphere.shape = BodyShape::Sphere;
  sphere.radius = 5.005;
  sphere.resolution = 32;
  const RigidBody body = makeRigidBody(sphere, 0.002);
  EXPECT_LT(body.grid.cellEntries(), 100 * body.grid.triangleCount());
}

TEST(Primitives, RejectBadArguments) {
  EXPECT_THROW(sphereMesh(-1, 16), std::invalid_argument);
  EXPECT_THROW(sphereMesh(1, 2), std::invalid_argument);
  EXPECT_THROW(boxMesh(Vec3(1, 0, 1), 4), std::invalid_argument);
  EXPECT_THROW(cylinderMesh(1, 1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace propice
