// Meshes through assimp: the project's assets load; a missing or corrupt file gives a message
// naming the file and an empty mesh, never a crash.
#include "render/mesh_loader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "tests/temp_dir.h"

namespace tendril::render {
namespace {

TEST(MeshLoaderTest, ProjectAssetsLoad) {
  for (const char* name :
       {"base_plate.obj", "motor_housing.obj", "environment_cell.obj", "obstacle_rock.obj"}) {
    MeshData mesh;
    std::string error;
    EXPECT_TRUE(LoadMesh(AssetPath(name), &mesh, &error)) << error;
    EXPECT_GT(mesh.indices.size(), 30u) << name;
    EXPECT_EQ(mesh.positions.size(), mesh.normals.size()) << name;
  }
}

TEST(MeshLoaderTest, BasePlateTopIsAtZeroWhereTheArmStarts) {
  MeshData mesh;
  std::string error;
  ASSERT_TRUE(LoadMesh(AssetPath("base_plate.obj"), &mesh, &error)) << error;
  float z_max = -1, z_min = 1;
  for (const auto& p : mesh.positions) {
    z_max = std::max(z_max, p.z());
    z_min = std::min(z_min, p.z());
  }
  EXPECT_NEAR(z_min, -0.008f, 1e-5);
  EXPECT_LE(z_max, 0.0031f);  // bolt heads
}

TEST(MeshLoaderTest, MissingFileNamesThePath) {
  MeshData mesh;
  std::string error;
  EXPECT_FALSE(LoadMesh("/nonexistent/arm_base.obj", &mesh, &error));
  EXPECT_NE(error.find("/nonexistent/arm_base.obj"), std::string::npos) << error;
  EXPECT_TRUE(mesh.empty());
}

TEST(MeshLoaderTest, CorruptFileIsRejected) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("tendril_corrupt.obj");
  {
    std::ofstream out(path, std::ios::binary);
    out << "v 1 2\nf 1 2 3 4 5\nv nan nan nan\n\x01\x02 garbage \xff\n";
  }
  MeshData mesh;
  std::string error;
  EXPECT_FALSE(LoadMesh(path, &mesh, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_TRUE(mesh.empty());
  std::remove(path.c_str());
}

TEST(MeshLoaderTest, AssetPathKeepsAbsolutePaths) {
  EXPECT_EQ(AssetPath("/tmp/x.obj"), "/tmp/x.obj");
  EXPECT_NE(AssetPath("base_plate.obj").find("assets/base_plate.obj"), std::string::npos);
}

}  // namespace
}  // namespace tendril::render
