// Iso-surfacing of an implicit function with OpenVDB (issue 3): the function
// is sampled into a sparse FloatGrid block by block and meshed with
// openvdb::tools::volumeToMesh, which gives a closed, manifold surface.
//
// Blocks are OpenVDB's 8³ leaves. A block whose centre value exceeds what
// the bound on f's variation allows for a surface within reach is stored as a tile
// (inside) or left as background (outside), so the work follows the surface
// rather than the volume. This is the only file that includes OpenVDB: its
// headers are heavy.
#include "sherd/synth.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <memory>

namespace sherd {

namespace {

using Leaf = openvdb::FloatTree::LeafNodeType;
constexpr int kBlock = 8;
static_assert(Leaf::DIM == kBlock);

enum class BlockState : std::uint8_t { outside, inside, near };

/// Signed volume of a closed mesh, positive when it is oriented outward.
double signed_volume(const Mesh& mesh) {
  double volume = 0;
  for (const Triangle& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
    volume += a.dot(b.cross(c));
  }
  return volume / 6.0;
}

}  // namespace

Mesh iso_surface(const std::function<double(const Eigen::Vector3d&)>& f, const SampleGrid& grid,
                 double lipschitz, double slack) {
  const double h = grid.voxel_size;
  const std::array<int, 3> blocks{(grid.dims[0] + kBlock - 1) / kBlock, (grid.dims[1] + kBlock - 1) / kBlock,
                                  (grid.dims[2] + kBlock - 1) / kBlock};
  const std::size_t block_count = static_cast<std::size_t>(blocks[0]) * blocks[1] * blocks[2];
  const auto block_origin = [&](std::size_t b) {
    const int i = static_cast<int>(b % blocks[0]);
    const int j = static_cast<int>(b / blocks[0] % blocks[1]);
    const int k = static_cast<int>(b / blocks[0] / blocks[1]);
    return openvdb::Coord(i * kBlock, j * kBlock, k * kBlock);
  };
  const auto position = [&](double i, double j, double k) {
    return Eigen::Vector3d(grid.origin + h * Eigen::Vector3d(i, j, k));
  };

  // A block is far when every sample in it, and every sample one step
  // beyond it, has the sign of its centre.
  const double half = 0.5 * (kBlock - 1);
  const double reach = lipschitz * h * (half * std::sqrt(3.0) + 1.5) + slack;
  const float background = static_cast<float>(2.0 * h);
  std::vector<BlockState> state(block_count, BlockState::outside);
  std::vector<std::unique_ptr<Leaf>> leaves(block_count);
  tbb::parallel_for(std::size_t{0}, block_count, [&](std::size_t b) {
    const openvdb::Coord o = block_origin(b);
    const double centre = f(position(o.x() + half, o.y() + half, o.z() + half));
    if (std::abs(centre) > reach) {
      state[b] = centre < 0 ? BlockState::inside : BlockState::outside;
      return;
    }
    state[b] = BlockState::near;
    auto leaf = std::make_unique<Leaf>(o, background, false);
    for (openvdb::Index n = 0; n < Leaf::SIZE; ++n) {
      const openvdb::Coord c = o + Leaf::offsetToLocalCoord(n);
      leaf->setValueOn(n, static_cast<float>(f(position(c.x(), c.y(), c.z()))));
    }
    leaves[b] = std::move(leaf);
  });

  auto vdb = openvdb::FloatGrid::create(background);
  openvdb::FloatTree& tree = vdb->tree();
  for (std::size_t b = 0; b < block_count; ++b) {
    if (state[b] == BlockState::near)
      tree.addLeaf(leaves[b].release());
    else if (state[b] == BlockState::inside)
      tree.addTile(1, block_origin(b), -background, false);
  }

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*vdb, points, triangles, quads, 0.0, 0.0, false);

  Mesh mesh;
  mesh.positions.reserve(points.size());
  for (const openvdb::Vec3s& p : points)
    mesh.positions.push_back(position(p.x(), p.y(), p.z()).cast<float>());
  mesh.triangles.reserve(triangles.size() + 2 * quads.size());
  for (const openvdb::Vec3I& t : triangles) mesh.triangles.push_back({t.x(), t.y(), t.z()});
  for (const openvdb::Vec4I& q : quads) {
    const auto& p = mesh.positions;
    if ((p[q[0]] - p[q[2]]).squaredNorm() <= (p[q[1]] - p[q[3]]).squaredNorm()) {
      mesh.triangles.push_back({q[0], q[1], q[2]});
      mesh.triangles.push_back({q[0], q[2], q[3]});
    } else {
      mesh.triangles.push_back({q[0], q[1], q[3]});
      mesh.triangles.push_back({q[1], q[2], q[3]});
    }
  }
  if (signed_volume(mesh) < 0)
    for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

}  // namespace sherd
