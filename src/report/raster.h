// A small z-buffer rasteriser for the pictures (render_png.h says why it is
// ours): opaque triangles with a colour each and interpolated normals under
// a headlight, then polylines drawn over the visible surface.
#pragma once

#include "sherd/report/render_png.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace sherd::raster {

using Rgb = std::array<std::uint8_t, 3>;

/// A polyline over mesh vertices, drawn `width` sheet pixels wide, with a
/// dark `halo` pixels either side when halo > 0.
struct Polyline {
  std::span<const std::uint32_t> vertices;
  Rgb colour{};
  double width = 2;
  double halo = 0;
};

/// What every view draws.
struct Scene {
  const Mesh* mesh = nullptr;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< world point of the mesh's origin
  std::vector<Vec3> normals;           ///< per vertex, unit (zero where undefined)
  std::vector<Rgb> triangle_colour;    ///< per triangle
  std::vector<Polyline> lines;         ///< in drawing order (later on top)
  double depth_tolerance = 0;          ///< world units a line may lie behind the surface and still show
};

/// A vertex on the supersampled raster: x, y in fixed point, and depth.
struct Projected {
  std::int32_t x, y;
  float z;
};

/// The buffers of one view, kept by a thread from view to view (fresh
/// pages cost more here than drawing into them).
struct Workspace {
  std::vector<Projected> vertices;
  std::vector<float> depth;
  std::vector<std::uint32_t> triangle;
  std::vector<Rgb> colour;
};

/// Area-weighted vertex normals of `mesh` (the pipeline's stage 2 on the
/// input positions, without building the vertex–triangle rows).
[[nodiscard]] std::vector<Vec3> vertex_normals(const Mesh& mesh);

/// Draws `view` of `scene` into its tile of `target`, each pixel the mean of
/// supersample² samples, over `background`.
void draw_view(const Scene& scene, const SheetView& view, Image& target, int supersample, Rgb background,
               Workspace& workspace);

}  // namespace sherd::raster
