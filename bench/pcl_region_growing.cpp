// PCL's region growing on a mesh's vertices, the comparison of the "sherd
// against PCL region growing" section of bench/README.md. The mesh is read
// with sherd's reader (so reading costs both programs the same), its
// vertices become a pcl::PointCloud<PointXYZ>, normals come from
// pcl::NormalEstimationOMP on the K nearest neighbours of a k-d tree, and
// pcl::RegionGrowing<PointXYZ, Normal> runs with the settings of PCL's own
// tutorial: smoothness SMOOTH degrees, curvature threshold 1.0, minimum
// cluster size 50, K neighbours. Prints the cluster count and the time of
// each step, so that a script can take region growing alone.
//
//   sherd_bench_pcl_region_growing MESH [SMOOTH_DEG=3] [K=30]
#include "sherd/io/read_mesh.h"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [SMOOTH_DEG=3] [K=30]\n", argv[0]);
    return 2;
  }
  try {
    const double smooth_deg = argc > 2 ? std::stod(argv[2]) : 3.0;
    const int k = argc > 3 ? std::stoi(argv[3]) : 30;

    auto start = Clock::now();
    const sherd::LoadedMesh loaded = sherd::read_mesh(argv[1]);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->reserve(loaded.mesh.vertex_count());
    for (const sherd::Vec3& p : loaded.mesh.positions) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    const double read_s = seconds_since(start);

    start = Clock::now();
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation;
    estimation.setSearchMethod(tree);
    estimation.setInputCloud(cloud);
    estimation.setKSearch(k);
    estimation.compute(*normals);
    const double normals_s = seconds_since(start);

    // Region growing alone: it sets the tree's cloud again (the k-d tree is
    // rebuilt) and finds the K neighbours of every point before growing.
    start = Clock::now();
    pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> growing;
    growing.setMinClusterSize(50);
    growing.setMaxClusterSize(static_cast<int>(cloud->size()));
    growing.setSearchMethod(tree);
    growing.setNumberOfNeighbours(static_cast<unsigned>(k));
    growing.setInputCloud(cloud);
    growing.setInputNormals(normals);
    growing.setSmoothnessThreshold(static_cast<float>(smooth_deg / 180.0 * std::numbers::pi));
    growing.setCurvatureThreshold(1.0f);
    std::vector<pcl::PointIndices> clusters;
    growing.extract(clusters);
    const double growing_s = seconds_since(start);

    std::size_t clustered = 0, largest = 0;
    for (const pcl::PointIndices& c : clusters) {
      clustered += c.indices.size();
      largest = std::max(largest, c.indices.size());
    }
    std::printf("points %zu\nclusters %zu\nclustered_points %zu\nlargest_cluster %zu\n", cloud->size(),
                clusters.size(), clustered, largest);
    std::printf("read_s %.3f\nnormals_s %.3f\nregion_growing_s %.3f\n", read_s, normals_s, growing_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
