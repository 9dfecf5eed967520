// The pcl::Filter wrapper: same voxels as the VoxelGrid API, lattice and
// fields carried through, refusals.
#include "topopose/thinning/topological_thinning.h"

#include "topopose/common/voxel_grid_pcl.h"

#include "shapes.h"
#include "test_support.h"
#include "topology_check.h"

#include <set>
#include <tuple>

namespace {

using namespace topopose;
using namespace topopose::test;

using Key = std::tuple<long, long, long>;

template <typename P>
std::set<Key> latticeKeys(const pcl::PointCloud<P>& c, const Eigen::Vector3d& origin, double s) {
  std::set<Key> keys;
  for (const auto& p : c) {
    const Eigen::Vector3d q = (p.getVector3fMap().template cast<double>() - origin) / s;
    keys.emplace(std::lround(q.x()), std::lround(q.y()), std::lround(q.z()));
  }
  return keys;
}

std::set<Key> latticeKeys(const VoxelGrid& g, const Eigen::Vector3d& origin, double s) {
  std::set<Key> keys;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      const Eigen::Vector3d q = (g.toWorld(i) - origin) / s;
      keys.emplace(std::lround(q.x()), std::lround(q.y()), std::lround(q.z()));
    }
  return keys;
}

// A star on a lattice of spacing 0.01 through a non-zero origin.
VoxelGrid worldStar() {
  VoxelGrid g = starShape(4);
  VoxelGrid w(g.dims(), Eigen::Vector3d(0.3, -0.2, 1.1), 0.01);
  w.data() = g.data();
  return w;
}

TEST(TopologicalThinningFilter, SameVoxelsAsTheGridApi) {
  const VoxelGrid g = worldStar();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>(toPointCloud(g)));
  thinning::TopologicalThinning<pcl::PointXYZ> f;
  EXPECT_EQ(f.getClassName(), "TopologicalThinning");
  f.setInputCloud(cloud);
  f.setVoxelSize(0.01);
  f.setOrigin(g.origin());
  f.setSelectionRule(thinning::SelectionRule::MaxDistance);
  pcl::PointCloud<pcl::PointXYZ> out;
  f.filter(out);
  thinning::ThinningOptions o;
  o.selection = thinning::SelectionRule::MaxDistance;
  const VoxelGrid s = thinning::skeletonize(g, o);
  EXPECT_EQ(out.size(), s.count());
  EXPECT_EQ(out.width, out.size());
  EXPECT_EQ(latticeKeys(out, g.origin(), 0.01), latticeKeys(s, g.origin(), 0.01));
  EXPECT_EQ(f.getResult().remaining, s.count());
  // Output points are voxel centres of the lattice.
  for (const auto& p : out) {
    const Eigen::Vector3d q = (p.getVector3fMap().cast<double>() - g.origin()) / 0.01;
    EXPECT_NEAR(q.x(), std::round(q.x()), 1e-3);
  }
}

TEST(TopologicalThinningFilter, LabelsAndJitterCarriedThrough) {
  const VoxelGrid g = worldStar();
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZL>);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) {
      const Eigen::Vector3d p = g.toWorld(i) + Eigen::Vector3d(0.002, -0.003, 0.001);  // jitter
      pcl::PointXYZL q;
      q.x = static_cast<float>(p.x());
      q.y = static_cast<float>(p.y());
      q.z = static_cast<float>(p.z());
      q.label = 7;
      cloud->push_back(q);
    }
  thinning::TopologicalThinning<pcl::PointXYZL> f;
  f.setInputCloud(cloud);
  f.setVoxelSize(0.01);
  f.setOrigin(g.origin());
  pcl::PointCloud<pcl::PointXYZL> out;
  f.filter(out);
  ASSERT_FALSE(out.empty());
  for (const auto& p : out) EXPECT_EQ(p.label, 7u);
  EXPECT_EQ(latticeKeys(out, g.origin(), 0.01), latticeKeys(thinning::skeletonize(g), g.origin(), 0.01));
}

TEST(TopologicalThinningFilter, AnchorsInWorldCoordinates) {
  const VoxelGrid g = worldStar();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>(toPointCloud(g)));
  // A surface voxel of the central ball.
  Eigen::Vector3i v = g.dims() / 2;
  while (g.at(v)) ++v.x();
  --v.x();
  thinning::TopologicalThinning<pcl::PointXYZ> f;
  f.setInputCloud(cloud);
  f.setVoxelSize(0.01);
  f.setAnchors({g.toWorld(v) + Eigen::Vector3d(0.001, 0, 0)});
  pcl::PointCloud<pcl::PointXYZ> out;
  f.filter(out);
  EXPECT_EQ(f.getResult().anchors.size(), 1u);
  EXPECT_EQ(latticeKeys(out, g.origin(), 0.01).count(Key(v.x(), v.y(), v.z())), 1u);
}

TEST(TopologicalThinningFilter, BadVoxelSizeGivesEmptyOutput) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->push_back(pcl::PointXYZ(0, 0, 0));
  thinning::TopologicalThinning<pcl::PointXYZ> f;
  f.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> out;
  f.filter(out);  // voxel size not set
  EXPECT_TRUE(out.empty());
  f.setVoxelSize(0.5);
  f.filter(out);
  EXPECT_EQ(out.size(), 1u);
}

}  // namespace

// Every parameter a setter takes is what its getter returns.
TEST(TopologicalThinningParameters, GettersReturnWhatTheSettersTook) {
  topopose::thinning::TopologicalThinning<pcl::PointXYZ> f;
  EXPECT_FALSE(f.getOrigin());
  EXPECT_TRUE(f.getAnchors().empty());
  EXPECT_FALSE(f.getBorderAnchors());
  f.setVoxelSize(0.02);
  f.setOrigin(Eigen::Vector3d(0.01, 0.01, 0.01));
  f.setAnchors({Eigen::Vector3d(0.1, 0.2, 0.3)});
  f.setBorderAnchors(true);
  f.setPersistence(3);
  f.setSelectionRule(topopose::thinning::SelectionRule::MaxDistance);
  f.setThreads(2);
  f.setStrictThinness(false);
  EXPECT_EQ(f.getVoxelSize(), 0.02);
  ASSERT_TRUE(f.getOrigin());
  EXPECT_EQ(*f.getOrigin(), Eigen::Vector3d(0.01, 0.01, 0.01));
  ASSERT_EQ(f.getAnchors().size(), 1u);
  EXPECT_EQ(f.getAnchors()[0], Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(f.getBorderAnchors());
  EXPECT_EQ(f.getPersistence(), 3);
  EXPECT_EQ(f.getSelectionRule(), topopose::thinning::SelectionRule::MaxDistance);
  EXPECT_EQ(f.getThreads(), 2);
  EXPECT_FALSE(f.getStrictThinness());
  f.clearOrigin();
  EXPECT_FALSE(f.getOrigin());
}

// The filter's error contract is PCL's: bad input is reported with
// PCL_ERROR and gives an empty output, never an exception (two points 1000
// apart on voxels of 1 mm would need 1e18 voxels).
TEST(TopologicalThinningParameters, BadInputGivesAnEmptyOutputNotAnException) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->push_back(pcl::PointXYZ(0, 0, 0));
  cloud->push_back(pcl::PointXYZ(1000, 1000, 1000));
  topopose::thinning::TopologicalThinning<pcl::PointXYZ> f;
  f.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> out;
  f.setVoxelSize(0.001);
  EXPECT_NO_THROW(f.filter(out));
  EXPECT_TRUE(out.empty());
  f.setVoxelSize(0.0);
  EXPECT_NO_THROW(f.filter(out));
  EXPECT_TRUE(out.empty());
  // The same two points on voxels of 100 m: two isolated voxels, kept.
  f.setVoxelSize(100.0);
  f.filter(out);
  EXPECT_EQ(out.size(), 2u);
}
