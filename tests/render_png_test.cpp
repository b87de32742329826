// The sheet of `sherd segment --render` on a box whose six sides are known
// faces: every side shows in its own colour where the views see it, the
// fracture side apart from the others, and the PNG holds that image.
#include "sherd/descriptors.h"
#include "sherd/edge_lines.h"
#include "sherd/errors.h"
#include "sherd/report/render_png.h"
#include "sherd/report/write_pictures.h"
#include "sherd/report/write_result.h"
#include "shapes.h"

#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <set>

namespace sherd {
namespace {

namespace fs = std::filesystem;

/// A 4 × 3 × 2 box segmented into its six sides; side 1 (+z) is the
/// fracture face, with rough vertices.
struct BoxResult {
  Mesh mesh;
  SegmentResult result;
  ResultContext context;
  std::vector<Vec3> side_centre, side_normal;
};

BoxResult segmented_box() {
  BoxResult box;
  auto builder = test::box(4, 3, 2, 0.1);
  box.mesh = builder.mesh();
  const std::size_t n = box.mesh.vertex_count();
  SegmentResult& r = box.result;
  r.labels.face_of_vertex.assign(builder.patch_of_vertex().begin(), builder.patch_of_vertex().end());
  r.labels.count = 6;
  r.fracture = {0, 1, 0, 0, 0, 0};
  r.roughness.resize(n);
  for (std::size_t v = 0; v < n; ++v) r.roughness[v] = r.labels.face_of_vertex[v] == 1 ? 0.05f : 0.001f;
  r.threshold = {.value = 0.01, .automatic = true, .otsu = 0.01, .separability = 0.9, .weak = false};
  r.edge.assign(n, 0);
  const Csr neighbours = vertex_neighbours(box.mesh);
  const Csr triangles = vertex_triangles(box.mesh);
  r.triangle_face = triangle_faces(box.mesh.triangles, r.labels);
  r.lines = edge_lines(box.mesh, neighbours, triangles, r.triangle_face, r.fracture);
  r.faces = describe_faces(box.mesh, r.labels, r.fracture, r.triangle_face, r.roughness, r.lines);
  box.context.input = "box.ply";
  box.context.mean_edge = 0.1;
  box.side_centre = {{2, 1.5f, 0}, {2, 1.5f, 2}, {2, 0, 1}, {2, 3, 1}, {0, 1.5f, 1}, {4, 1.5f, 1}};
  box.side_normal = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
  return box;
}

/// How far `pixel` is from some shade s·base of `base` (the largest channel
/// error after the best s).
double shade_error(std::array<std::uint8_t, 3> pixel, std::array<std::uint8_t, 3> base) {
  double dot = 0, norm = 0;
  for (int k = 0; k < 3; ++k) dot += double(pixel[k]) * base[k], norm += double(base[k]) * base[k];
  const double s = dot / norm;
  double worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(pixel[k] - s * base[k]));
  return worst;
}

TEST(RenderPng, EverySideSeenShowsItsFaceColourAtItsCentre) {
  const BoxResult box = segmented_box();
  const RenderedSheet sheet = render_sheet(box.mesh, box.result, box.context, {.width = 1200});
  ASSERT_EQ(sheet.views.size(), 6u);
  EXPECT_EQ(sheet.image.width, 1200);
  std::size_t checked = 0;
  std::set<int> sides_seen;
  for (const SheetView& view : sheet.views) {
    for (int side = 0; side < 6; ++side) {
      const Eigen::Vector3d towards = view.axes.row(2).transpose();
      if (box.side_normal[side].cast<double>().dot(towards) < 0.3) continue;  // seen edge-on or from behind
      const Eigen::Vector2d at = view.project(box.side_centre[side]);
      const int x = static_cast<int>(at.x()), y = static_cast<int>(at.y());
      ASSERT_GE(x, view.x);
      ASSERT_LT(x, view.x + view.size);
      ASSERT_GE(y, view.y);
      ASSERT_LT(y, view.y + view.size);
      const auto pixel = sheet.image.at(x, y);
      // The side's own colour, shaded, and nearer to it than to any other face's.
      const auto own = face_colour(side, box.result.fracture[side]);
      EXPECT_LT(shade_error(pixel, own), 4.0) << view.name << " side " << side;
      for (int other = 0; other < 6; ++other) {
        if (other == side) continue;
        EXPECT_LT(shade_error(pixel, own), shade_error(pixel, face_colour(other, box.result.fracture[other])))
            << view.name << " side " << side << " vs " << other;
      }
      // Lit, not black: some light falls on every side the view sees.
      EXPECT_GT(int(pixel[0]) + pixel[1] + pixel[2], 120) << view.name << " side " << side;
      ++checked;
      sides_seen.insert(side);
    }
  }
  EXPECT_GE(checked, 10u);
  EXPECT_EQ(sides_seen.size(), 6u) << "the six views together see every side";
}

TEST(RenderPng, FractureSideIsWarmAndOriginalSidesCool) {
  const BoxResult box = segmented_box();
  const RenderedSheet sheet = render_sheet(box.mesh, box.result, box.context, {.width = 1200});
  const SheetView& front = sheet.views[0];
  for (int side = 0; side < 6; ++side) {
    const Eigen::Vector3d towards = front.axes.row(2).transpose();
    if (box.side_normal[side].cast<double>().dot(towards) < 0.3) continue;
    const Eigen::Vector2d at = front.project(box.side_centre[side]);
    const auto p = sheet.image.at(int(at.x()), int(at.y()));
    if (box.result.fracture[side]) EXPECT_GT(p[0], p[2] + 60) << "fracture: red well above blue";
    else EXPECT_LT(p[0], std::max(p[1], p[2])) << "original: not red";
  }
}

TEST(RenderPng, SheetHasContentAndTheBackgroundDoesNotFillIt) {
  const BoxResult box = segmented_box();
  const RenderedSheet sheet = render_sheet(box.mesh, box.result, box.context);
  EXPECT_EQ(sheet.image.width, 1600);
  const auto background = sheet.image.at(1, 1);
  std::size_t same = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < sheet.image.height; ++y)
    for (int x = 0; x < sheet.image.width; ++x) {
      const auto p = sheet.image.at(x, y);
      same += p == background;
      colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  const double pixels = double(sheet.image.width) * sheet.image.height;
  EXPECT_LT(double(same) / pixels, 0.5);
  EXPECT_GT(colours.size(), 200u);
  // Every view draws the box over a good share of its tile.
  for (const SheetView& view : sheet.views) {
    const auto tile = sheet.image.at(view.x + 2, view.y + view.size - 3);
    std::size_t covered = 0;
    for (int y = view.y; y < view.y + view.size; ++y)
      for (int x = view.x; x < view.x + view.size; ++x) covered += sheet.image.at(x, y) != tile;
    EXPECT_GT(covered, std::size_t(0.15 * view.size * view.size)) << view.name;
  }
  // Each face colour appears, shaded, somewhere on the sheet.
  for (int side = 0; side < 6; ++side) {
    const auto own = face_colour(side, box.result.fracture[side]);
    std::size_t matches = 0;
    for (std::uint32_t c : colours)
      matches += shade_error({std::uint8_t(c >> 16), std::uint8_t(c >> 8), std::uint8_t(c)}, own) < 2 &&
                 ((c >> 16) & 255) + ((c >> 8) & 255) + (c & 255) > 150;
    EXPECT_GT(matches, 0u) << "side " << side;
  }
}

TEST(RenderPng, EdgeLinesAreDrawnOnTheVisibleSeams) {
  // A crease of the box seen by the front view, half-way along: the pixel
  // there is the outline's or the crease's line colour, not a face's.
  const BoxResult box = segmented_box();
  const RenderedSheet sheet = render_sheet(box.mesh, box.result, box.context, {.width = 1200});
  std::size_t on_line = 0, tried = 0;
  for (const EdgeLine& line : box.result.lines) {
    const Vec3 mid = box.mesh.positions[line.vertices[line.vertices.size() / 2]];
    for (const SheetView& view : sheet.views) {
      // Only seams between two sides the view sees: not on the silhouette.
      const Eigen::Vector3d towards = view.axes.row(2).transpose();
      if (box.side_normal[line.face_a].cast<double>().dot(towards) < 0.3 ||
          box.side_normal[line.face_b].cast<double>().dot(towards) < 0.3)
        continue;
      // The line is 1.5 pixels wide here: some pixel beside the point is its colour.
      const Eigen::Vector2d at = view.project(mid);
      int nearest = 255;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto p = sheet.image.at(int(at.x()) + dx, int(at.y()) + dy);
          const auto c = line_colour(line.kind);
          int worst = 0;
          for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(p[k]) - int(c[k])));
          nearest = std::min(nearest, worst);
        }
      ++tried;
      on_line += nearest < 30;
    }
  }
  EXPECT_GE(tried, 6u);
  EXPECT_EQ(on_line, tried);
}

TEST(RenderPng, PngFileHoldsTheSheet) {
  const BoxResult box = segmented_box();
  const fs::path dir = fs::temp_directory_path() / "sherd_render_png_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = write_render(dir, box.mesh, box.result, box.context, {.width = 800});
  EXPECT_EQ(path.filename(), "box.png");
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) << image.message;
  const RenderedSheet sheet = render_sheet(box.mesh, box.result, box.context, {.width = 800});
  EXPECT_EQ(int(image.width), sheet.image.width);
  EXPECT_EQ(int(image.height), sheet.image.height);
  EXPECT_TRUE(pixels == sheet.image.rgb);

  const IndexEntry entry = write_pictures(dir / "box", dir, box.mesh, box.result, box.context, {.png = true, .render = {}, .html = false, .thumbnail = true});
  EXPECT_EQ(entry.link, "box.png");
  EXPECT_EQ(entry.faces, 6u);
  EXPECT_EQ(entry.fracture_faces, 1u);
  EXPECT_TRUE(fs::exists(dir / "box.thumb.png"));
  fs::remove_all(dir);
}

TEST(RenderPng, DegenerateInputsGiveASheet) {
  // An empty result and a single triangle: a sheet, no crash.
  Mesh one;
  one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  SegmentResult r;
  r.labels.face_of_vertex = {0, 0, 0};
  r.labels.count = 1;
  r.fracture = {0};
  r.roughness = {0, 0, 0};
  r.triangle_face = {0};
  r.warnings = {"the whole mesh is one face"};
  ResultContext c;
  c.input = "one.ply";
  const RenderedSheet sheet = render_sheet(one, r, c, {.width = 600});
  EXPECT_EQ(sheet.image.width, 600);
  const RenderedSheet empty = render_sheet(Mesh{}, SegmentResult{}, c, {.width = 600});
  EXPECT_EQ(empty.image.width, 600);
}

TEST(RenderPng, SizesThatWouldAskForGigabytesAreRefused) {
  // Before any buffer is made: InvalidParams, not std::bad_alloc or length_error.
  const BoxResult box = segmented_box();
  EXPECT_THROW((void)render_sheet(box.mesh, box.result, box.context, {.width = 1'000'000}), InvalidParams);
  for (const int size : {0, -256, 100'000})
    EXPECT_THROW((void)render_thumbnail(box.mesh, box.result, size), InvalidParams) << size;
  EXPECT_EQ(render_thumbnail(box.mesh, box.result, 32).width, 32);
}

}  // namespace
}  // namespace sherd
