#include "canvas/proxy_mesh.h"

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace impasto {
namespace {

using test::MeshArrays;

void expect_invalid(const MeshArrays& m, const std::string& fragment) {
  try {
    m.mesh();
    FAIL() << "expected std::invalid_argument mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ProxyMesh, RejectsMeshesWithoutFacesOrWithBadData) {
  MeshArrays m = test::cube_mesh();
  MeshArrays empty = m;
  empty.triangles.clear();
  expect_invalid(empty, "no triangles");
  MeshArrays nan = m;
  nan.vertices[3].y = std::nan("");
  expect_invalid(nan, "vertex 3");
  MeshArrays inf = m;
  inf.vertices[5].z = std::numeric_limits<double>::infinity();
  expect_invalid(inf, "vertex 5");
  MeshArrays out_of_range = m;
  out_of_range.triangles[7][1] = 8;
  expect_invalid(out_of_range, "triangle 7");
  MeshArrays negative = m;
  negative.triangles[2][0] = -1;
  expect_invalid(negative, "triangle 2");
}

TEST(ProxyMesh, ClosedCubeIsAClosedManifoldWithItsVolume) {
  const ProxyMesh mesh = test::cube_mesh().mesh();
  const ProxyTopology& t = mesh.topology();
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_EQ(t.edge_count, 18);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_NEAR(t.signed_volume, 8.0, 1e-12);
  EXPECT_EQ(t.degenerate_triangles, 0);
  EXPECT_NE(t.describe().find("closed 2-manifold"), std::string::npos);
  // Every triangle side has an edge; shared sides share it.
  for (int32_t e : mesh.triangle_edges()) EXPECT_TRUE(e >= 0 && e < t.edge_count);
  const ProxyMesh sphere = test::geodesic_sphere(5).mesh();
  EXPECT_TRUE(sphere.topology().closed_manifold());
  EXPECT_TRUE(test::l_shape_mesh().mesh().topology().closed_manifold());
  EXPECT_NEAR(test::l_shape_mesh().mesh().topology().signed_volume, 3.0, 1e-12);
}

// A small closed mesh far from the origin keeps its volume and so its orientation (summed
// about the origin, the volume of a sphere of radius 1e-3 at 2000 units came out negative).
TEST(ProxyMesh, SmallMeshFarFromTheOriginKeepsItsVolume) {
  test::MeshArrays sphere = test::geodesic_sphere(6, 1e-3);
  const double near_volume = sphere.mesh().topology().signed_volume;
  EXPECT_GT(near_volume, 0.0);
  for (Vec3& v : sphere.vertices) v += Vec3(1e3, -2e3, 5e2);
  EXPECT_NEAR(sphere.mesh().topology().signed_volume, near_volume, 1e-6 * near_volume);
  const test::MeshArrays box = test::box_mesh(Vec3(5e3, 5e3, 5e3), Vec3(5e3 + 1e-3, 5e3 + 2e-3, 5e3 + 3e-3));
  EXPECT_NEAR(box.mesh().topology().signed_volume, 6e-9, 1e-14);
}

TEST(ProxyMesh, ReportsHolesNonManifoldEdgesVerticesAndOrientation) {
  MeshArrays open = test::cube_mesh();
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);  // one face
  const ProxyTopology t = open.mesh().topology();
  EXPECT_FALSE(t.closed_manifold());
  EXPECT_EQ(t.boundary_edges, 4);
  EXPECT_NE(t.describe().find("4 boundary edges"), std::string::npos) << t.describe();

  MeshArrays fin = test::cube_mesh();  // a third triangle on the edge (0, 1)
  fin.vertices.push_back(Vec3(0.0, -2.0, -1.0));
  fin.triangles.push_back({0, 1, 8});
  EXPECT_EQ(fin.mesh().topology().non_manifold_edges, 1);

  MeshArrays flipped = test::cube_mesh();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_EQ(flipped.mesh().topology().inconsistently_oriented_edges, 3);
  EXPECT_FALSE(flipped.mesh().topology().closed_manifold());

  // Two cubes touching at one corner: every edge is manifold, the corner is not.
  MeshArrays a = test::box_mesh(Vec3(-1.0), Vec3(0.0)), b = test::box_mesh(Vec3(0.0), Vec3(1.0));
  MeshArrays both = a;
  for (const Vec3& v : b.vertices) both.vertices.push_back(v);
  for (ProxyTriangle t2 : b.triangles) {
    for (int32_t& v : t2) v = (v == 0) ? 7 : v + 8;  // b's corner 0 is a's corner 7
    both.triangles.push_back(t2);
  }
  const ProxyTopology touching = both.mesh().topology();
  EXPECT_EQ(touching.non_manifold_edges, 0);
  EXPECT_EQ(touching.boundary_edges, 0);
  EXPECT_EQ(touching.non_manifold_vertices, 1);
  EXPECT_FALSE(touching.closed_manifold());
}

TEST(ProxyMesh, CountsZeroAreaTriangles) {
  MeshArrays m = test::cube_mesh();
  m.triangles.push_back({0, 0, 1});  // repeated vertex
  m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));
  m.triangles.push_back({0, 8, 1});  // collinear
  const ProxyMesh mesh = m.mesh();
  EXPECT_EQ(mesh.topology().degenerate_triangles, 2);
  EXPECT_TRUE(mesh.degenerate(12));
  EXPECT_TRUE(mesh.degenerate(13));
  EXPECT_FALSE(mesh.degenerate(0));
}

}  // namespace
}  // namespace impasto
