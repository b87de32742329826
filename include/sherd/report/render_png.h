// The picture of a result, `sherd segment --render`: NAME.png, one sheet per
// fragment that a person can judge at a glance.
//
// The sheet shows the fragment from six viewpoints taken from its principal
// axes (the two that look onto its largest extent first, then the two
// across its middle axis, then two opposite three-quarter views), shaded,
// each face in its colour of the PLY (face_colour: warm for fracture, cool
// for original), with the edge lines drawn on top in a colour per kind; a
// legend with the file name, counts, fracture share, the thresholds used and
// any warning; and a plot of the roughness the face types were judged by,
// per face, with the threshold marked, so that a weak split shows.
//
// Rendering is a small z-buffer rasteriser of our own (src/report/raster.cpp),
// not VTK or OpenGL: the picture needs opaque triangles, a headlight and
// lines, which is a few hundred lines of code, runs with no display and no
// GPU, renders a 1M-vertex fragment from six views in well under a second
// on two cores, and costs no dependency beyond libpng and FreeType.
#pragma once

#include "sherd/report/write_result.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sherd {

/// An 8-bit RGB raster, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width × height × 3

  Image() = default;
  Image(int w, int h, std::array<std::uint8_t, 3> fill = {0, 0, 0});
  [[nodiscard]] std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::uint8_t* p = rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3;
    return {p[0], p[1], p[2]};
  }
};

/// Writes `image` as a PNG, atomically. \throw IoError.
void write_png(const std::filesystem::path& path, const Image& image);

/// One orthographic view of the fragment on the sheet.
struct SheetView {
  std::string name;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< world point at the view's origin
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< rows: screen right, screen down, towards the viewer
  double scale = 1;                                   ///< sheet pixels per world unit
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();   ///< sheet pixel of `centre`
  int x = 0, y = 0, size = 0;                         ///< the square tile on the sheet

  /// Sheet pixel coordinates of a world point (pixel (i, j) covers [i, i+1) × [j, j+1)).
  [[nodiscard]] Eigen::Vector2d project(const Vec3& p) const;
  /// How far towards the viewer a world point is (larger: nearer).
  [[nodiscard]] double depth(const Vec3& p) const;
};

/// The colour of an edge line of each kind, on the sheet and in the page:
/// outline white (with a dark halo on the sheet), fracture ridge black,
/// crease magenta — apart from the warm fracture and cool original faces.
[[nodiscard]] std::array<std::uint8_t, 3> line_colour(LineKind kind);

struct RenderOptions {
  /// Sheet width in pixels, at most 16000 (a narrower one than 400 is drawn
  /// 400 wide); the height follows from the layout (≈ 0.85 × width).
  int width = 1600;
};

struct RenderedSheet {
  Image image;
  std::vector<SheetView> views;
};

/// The sheet's six views (front, back, side, opposite side, three-quarter,
/// opposite three-quarter), their camera only: centred on the surface's
/// centroid, not yet scaled or placed on a sheet.
[[nodiscard]] std::vector<SheetView> principal_views(const Mesh& mesh);

/// The sheet of one result. `context.input` names the fragment in the legend.
/// \throw IoError when the font cannot be loaded, InvalidParams for a width
///        beyond 16000.
[[nodiscard]] RenderedSheet render_sheet(const Mesh& mesh, const SegmentResult& result, const ResultContext& context,
                                         const RenderOptions& options = {});

/// One shaded view (the first of the sheet's) on its own, `size` pixels
/// square: the thumbnail of the batch index.
/// \throw InvalidParams for a size outside 1…4096.
[[nodiscard]] Image render_thumbnail(const Mesh& mesh, const SegmentResult& result, int size = 256);

/// Renders the sheet and writes OUTDIR/NAME.png. Returns its path.
std::filesystem::path write_render(const std::filesystem::path& outdir, const Mesh& mesh, const SegmentResult& result,
                                   const ResultContext& context, const RenderOptions& options = {});

}  // namespace sherd
