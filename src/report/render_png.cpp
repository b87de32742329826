// The sheet of `sherd segment --render` (render_png.h): views chosen from
// the principal axes, the legend and the roughness plot, composed on one
// image. The drawing itself is raster.cpp's and text.cpp's.
#include "sherd/report/render_png.h"

#include "picture_mesh.h"
#include "raster.h"
#include "text.h"

#include "sherd/errors.h"
#include "sherd/version.h"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace sherd {
namespace {

using raster::Rgb;
namespace fs = std::filesystem;

constexpr Rgb sheet_background{28, 31, 36}, tile_background{44, 48, 55};
constexpr Rgb text_colour{232, 234, 237}, dim_colour{160, 166, 176}, amber{255, 186, 73};
constexpr int supersample = 2;

/// The vertices some triangle uses (stray points do not count for the views).
std::vector<std::uint8_t> used_vertices(const Mesh& mesh) {
  std::vector<std::uint8_t> used(mesh.vertex_count(), 0);
  for (const Triangle& t : mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  return used;
}

/// Area-weighted centroid and principal axes of the surface, longest first,
/// each signed so that the surface's third moment along it is positive,
/// and right-handed: the same fragment gives the same views, never a mirror.
struct Frame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns e1, e2, e3
};

Frame principal_frame(const Mesh& mesh) {
  Frame frame;
  const Eigen::Vector3d anchor = mesh.positions.empty() ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                                                        : Eigen::Vector3d(mesh.positions[0].cast<double>());
  // Moments of the triangles' centroids weighted by area, relative to a
  // vertex (scans may lie far from the origin), in one pass.
  double total = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  const auto centroid_area = [&](const Triangle& t, Eigen::Vector3d& centroid) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>() - anchor, b = mesh.positions[t[1]].cast<double>() - anchor,
                          c = mesh.positions[t[2]].cast<double>() - anchor;
    centroid = (a + b + c) / 3;
    return 0.5 * (b - a).cross(c - a).norm();
  };
  for (const Triangle& t : mesh.triangles) {
    Eigen::Vector3d centroid;
    const double area = centroid_area(t, centroid);
    total += area, first += area * centroid, second += area * centroid * centroid.transpose();
  }
  if (total <= 0) return frame;
  const Eigen::Vector3d mean = first / total;
  const Eigen::Matrix3d covariance = second / total - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes;
  axes.col(0) = solver.eigenvectors().col(2);
  axes.col(1) = solver.eigenvectors().col(1);
  // The signs from the third moment, on at most about 200k triangles.
  const std::size_t stride = std::max<std::size_t>(1, mesh.triangle_count() / 200000);
  Eigen::Vector2d skew = Eigen::Vector2d::Zero();
  for (std::size_t t = 0; t < mesh.triangle_count(); t += stride) {
    Eigen::Vector3d centroid;
    const double area = centroid_area(mesh.triangles[t], centroid);
    const Eigen::Vector2d s = axes.leftCols<2>().transpose() * (centroid - mean);
    skew += area * s.cwiseProduct(s).cwiseProduct(s);
  }
  for (int k = 0; k < 2; ++k)
    if (skew[k] < 0) axes.col(k) = -axes.col(k);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  frame.centre = mean + anchor;
  frame.axes = axes;
  return frame;
}

/// A view looking at the fragment from direction `towards` (unit, from the
/// fragment to the viewer) with `up` as near screen-up as it can be.
SheetView look(const std::string& name, const Frame& frame, Eigen::Vector3d towards, const Eigen::Vector3d& up) {
  towards.normalize();
  Eigen::Vector3d upright = (up - up.dot(towards) * towards).normalized();
  const Eigen::Vector3d right = (-towards).cross(upright);
  SheetView view;
  view.name = name;
  view.centre = frame.centre;
  view.axes.row(0) = right.transpose();
  view.axes.row(1) = -upright.transpose();
  view.axes.row(2) = towards.transpose();
  return view;
}

/// The six views of the sheet: onto the largest extent (along ±e3), across
/// the middle axis (±e2), and two opposite three-quarter views that see
/// the ends (e1) as well.
std::vector<SheetView> principal_views(const Frame& frame) {
  const Eigen::Vector3d e1 = frame.axes.col(0), e2 = frame.axes.col(1), e3 = frame.axes.col(2);
  const Eigen::Vector3d oblique = 0.5 * e1 + 0.5 * e2 + 0.7 * e3;
  return {look("front", frame, e3, e2),
          look("back", frame, -e3, e2),
          look("side", frame, e2, e3),
          look("opposite side", frame, -e2, e3),
          look("three-quarter", frame, oblique, e2),
          look("opposite three-quarter", frame, -oblique, e2)};
}

/// Places every view in its tile at one common scale, the largest at which
/// each view's extent fits inside its tile (less `margin` pixels either
/// side and `caption` pixels on top), each centred in its tile.
void fit_views(std::vector<SheetView>& views, const PictureMesh& picture, const std::vector<std::uint8_t>& used,
               int margin, int caption) {
  const Mesh& mesh = picture.mesh;
  struct Box {
    Eigen::Vector2d lo, hi;
  };
  std::vector<Box> boxes(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t k) {
    Box box{Eigen::Vector2d::Constant(1e300), Eigen::Vector2d::Constant(-1e300)};
    const Eigen::Matrix<float, 2, 3> axes = views[k].axes.topRows<2>().cast<float>();
    const Eigen::Vector2f shift = axes * (picture.offset - views[k].centre).cast<float>();
    Eigen::Vector2f lo = Eigen::Vector2f::Constant(1e30f), hi = Eigen::Vector2f::Constant(-1e30f);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      if (!used[v]) continue;
      const Eigen::Vector2f s = axes * mesh.positions[v] + shift;
      lo = lo.cwiseMin(s), hi = hi.cwiseMax(s);
    }
    box.lo = lo.cast<double>(), box.hi = hi.cast<double>();
    if (box.lo.x() > box.hi.x()) box.lo = box.hi = Eigen::Vector2d::Zero();
    boxes[k] = box;
  });
  double scale = 1e300;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const double inner_w = views[k].size - 2.0 * margin, inner_h = views[k].size - 2.0 * margin - caption;
    const Eigen::Vector2d extent = boxes[k].hi - boxes[k].lo;
    scale = std::min({scale, inner_w / std::max(extent.x(), 1e-30), inner_h / std::max(extent.y(), 1e-30)});
  }
  if (!(scale < 1e300)) scale = 1;
  for (std::size_t k = 0; k < views.size(); ++k) {
    SheetView& v = views[k];
    v.scale = scale;
    const Eigen::Vector2d mid = 0.5 * (boxes[k].lo + boxes[k].hi);
    const Eigen::Vector2d tile_mid(v.x + 0.5 * v.size, v.y + caption + 0.5 * (v.size - caption));
    v.origin = tile_mid - scale * mid;
  }
}

double mean_triangle_edge(const Mesh& mesh) {
  double sum = 0;
  for (const Triangle& t : mesh.triangles)
    sum += (mesh.positions[t[1]] - mesh.positions[t[0]]).norm() + (mesh.positions[t[2]] - mesh.positions[t[1]]).norm() +
           (mesh.positions[t[0]] - mesh.positions[t[2]]).norm();
  return mesh.triangles.empty() ? 0 : sum / (3.0 * static_cast<double>(mesh.triangle_count()));
}

/// The surface, its colours and its lines, with lines `width` pixels wide.
raster::Scene make_scene(const PictureMesh& p, const SegmentResult& r, double width, double extent) {
  raster::Scene scene;
  scene.mesh = &p.mesh;
  scene.offset = p.offset;
  scene.normals = raster::vertex_normals(p.mesh);
  scene.triangle_colour.resize(p.mesh.triangle_count());
  for (std::size_t t = 0; t < p.mesh.triangle_count(); ++t) {
    const std::int32_t f = p.triangle_face[t];
    scene.triangle_colour[t] = face_colour(f, f >= 0 && static_cast<std::size_t>(f) < r.fracture.size() && r.fracture[f]);
  }
  // Creases under ridges under outlines: the line reassembly needs most on top.
  for (const LineKind kind : {LineKind::crease, LineKind::fracture_ridge, LineKind::outline})
    for (std::size_t l = 0; l < r.lines.size(); ++l)
      if (r.lines[l].kind == kind)
        scene.lines.push_back({p.lines[l], line_colour(kind), width, kind == LineKind::outline ? width / 2 : 0});
  scene.depth_tolerance = std::max(2.0 * mean_triangle_edge(p.mesh), 0.004 * extent);
  return scene;
}

std::string thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string number(double x) { return fmt::format("{:.3g}", x); }

/// "10⁻³" for a decade.
std::string decade(int exponent) {
  static const char* digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = "10";
  if (exponent < 0) out += "⁻";
  for (char c : std::to_string(std::abs(exponent))) out += digits[c - '0'];
  return out;
}

void fill_rect(Image& image, int x, int y, int w, int h, Rgb c) {
  for (int j = std::max(0, y); j < std::min(image.height, y + h); ++j)
    for (int i = std::max(0, x); i < std::min(image.width, x + w); ++i) {
      std::uint8_t* p = image.rgb.data() + (static_cast<std::size_t>(j) * image.width + i) * 3;
      p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
}

/// A line `width` pixels wide from (x0, y0) to (x1, y1); `dash` > 0 draws
/// dashes of that many pixels.
void draw_segment(Image& image, double x0, double y0, double x1, double y1, Rgb c, double width, double dash = 0) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  for (int s = 0; s <= steps; ++s) {
    const double u = static_cast<double>(s) / steps;
    if (dash > 0 && static_cast<int>(u * length / dash) % 2 == 1) continue;
    const double x = x0 + u * (x1 - x0), y = y0 + u * (y1 - y0);
    const int w = std::max(1, static_cast<int>(std::lround(width)));
    fill_rect(image, static_cast<int>(std::lround(x - width / 2)), static_cast<int>(std::lround(y - width / 2)), w, w, c);
  }
}

/// Sizes of the sheet, all proportional to its width.
struct Layout {
  double f = 1;
  int pad = 0, header = 0, banner_line = 0, tile = 0, bottom = 0;
  int px(double at_1600) const { return std::max(1, static_cast<int>(std::lround(at_1600 * f))); }
};

/// The plot of the judged roughness: one bar per face at its interior
/// median (stacked where faces share a bin, in the face's colour, height
/// its share of the vertices), the distribution of all interior points as
/// a grey curve behind, and the threshold (with the rough-patch level and
/// Otsu's own choice when clamped) as vertical lines.
void draw_plot(Image& image, text::Fonts& fonts, const Layout& L, int x, int y, int w, int h, const SegmentResult& r,
               const PictureMesh& j) {
  fill_rect(image, x, y, w, h, tile_background);
  const int small = L.px(14), body = L.px(16);
  fonts.draw(image, x + L.px(12), y + L.px(24),
             fmt::format("Roughness the face types were judged by: {} per face (interior median)", j.measure), body,
             text_colour);
  const int left = x + L.px(58), right = x + w - L.px(20), top = y + L.px(56), base = y + h - L.px(44);
  const double floor = std::max(j.floor, 1e-30);
  const double threshold = std::max(j.threshold.value, floor);
  const auto lg = [&](double v) { return std::log10(std::max(v, floor)); };

  std::vector<float> points;
  points.reserve(j.judged.size());
  for (std::size_t v = 0; v < j.judged.size(); ++v)
    if (j.interior[v] && j.labels.face_of_vertex[v] >= 0) points.push_back(static_cast<float>(lg(j.judged[v])));
  std::sort(points.begin(), points.end());
  const auto quantile = [&](double q) {
    return points.empty() ? lg(threshold) : points[static_cast<std::size_t>(q * static_cast<double>(points.size() - 1))];
  };
  double lo = std::min(lg(threshold) - 1.0, static_cast<double>(quantile(0.005)));
  double hi = std::max(lg(threshold) + 1.0, static_cast<double>(quantile(0.995)));
  for (std::size_t f = 0; f < j.face_median.size(); ++f)
    if (j.face_vertices[f] > 0) lo = std::min(lo, lg(j.face_median[f])), hi = std::max(hi, lg(j.face_median[f]));
  lo = std::floor(lo * 2) / 2, hi = std::ceil(hi * 2) / 2;
  if (hi - lo < 1) hi = lo + 1;
  const auto to_x = [&](double lv) { return left + (lv - lo) / (hi - lo) * (right - left); };

  // Faces: bins of 1/16 decade, stacked in face order.
  const int bins = std::max(8, static_cast<int>(std::lround((hi - lo) * 16)));
  double total = 0;
  for (float v : j.face_vertices) total += v;
  std::vector<double> height(bins, 0);
  std::vector<std::vector<std::size_t>> in_bin(bins);
  for (std::size_t f = 0; f < j.face_median.size(); ++f) {
    if (j.face_vertices[f] <= 0) continue;
    const int b = std::clamp(static_cast<int>((lg(j.face_median[f]) - lo) / (hi - lo) * bins), 0, bins - 1);
    in_bin[b].push_back(f);
    height[b] += j.face_vertices[f] / std::max(total, 1.0);
  }
  const double top_share = std::max(1e-9, *std::max_element(height.begin(), height.end()));
  // Bars and curve stay below the rows of threshold labels.
  const int bars_top = top + L.px(40);
  const double y_per_share = (base - bars_top) / top_share;

  // All interior points, as a curve normalised to the plot's height.
  if (!points.empty()) {
    const int curve_bins = bins * 2;
    std::vector<double> count(curve_bins, 0);
    for (float p : points) ++count[std::clamp(static_cast<int>((p - lo) / (hi - lo) * curve_bins), 0, curve_bins - 1)];
    const double most = std::max(1.0, *std::max_element(count.begin(), count.end()));
    double px = to_x(lo), py = base;
    for (int b = 0; b < curve_bins; ++b) {
      const double nx = to_x(lo + (b + 0.5) * (hi - lo) / curve_bins), ny = base - count[b] / most * (base - bars_top);
      draw_segment(image, px, py, nx, ny, Rgb{110, 116, 126}, L.f * 2);
      px = nx, py = ny;
    }
    draw_segment(image, px, py, to_x(hi), base, Rgb{110, 116, 126}, L.f * 2);
  }
  for (int b = 0; b < bins; ++b) {
    double level = base;
    const int bx0 = static_cast<int>(std::lround(to_x(lo + b * (hi - lo) / bins))) + 1;
    const int bx1 = static_cast<int>(std::lround(to_x(lo + (b + 1) * (hi - lo) / bins))) - 1;
    for (std::size_t f : in_bin[b]) {
      const double next = level - j.face_vertices[f] / std::max(total, 1.0) * y_per_share;
      const int y0 = static_cast<int>(std::lround(next)), y1 = static_cast<int>(std::lround(level));
      fill_rect(image, bx0, y0, std::max(1, bx1 - bx0), std::max(1, y1 - y0), face_colour(static_cast<std::int32_t>(f), r.fracture[f]));
      level = next;
    }
  }

  // Axes and ticks.
  fill_rect(image, left, base, right - left, std::max(1, L.px(1.5)), dim_colour);
  fill_rect(image, left, top, std::max(1, L.px(1.5)), base - top, dim_colour);
  for (int e = static_cast<int>(std::ceil(lo)); e <= static_cast<int>(std::floor(hi)); ++e) {
    const int tx = static_cast<int>(std::lround(to_x(e)));
    fill_rect(image, tx, base, std::max(1, L.px(1.5)), L.px(6), dim_colour);
    const std::string label = decade(e);
    fonts.draw(image, tx - fonts.width(label, small) / 2, base + L.px(22), label, small, dim_colour);
  }
  fonts.draw(image, left, base + L.px(38), fmt::format("{} (log scale)", j.measure), small, dim_colour);
  const std::string top_label = fmt::format("{:.0f} %", 100 * top_share);
  fonts.draw(image, left - L.px(8) - fonts.width(top_label, small), bars_top + L.px(5), top_label, small, dim_colour);
  fill_rect(image, left - L.px(5), bars_top, L.px(5), std::max(1, L.px(1.5)), dim_colour);
  fonts.draw(image, left - L.px(8) - fonts.width("0", small), base, "0", small, dim_colour);
  // The key on the right of the axis label, as long as it fits.
  const int room = right - left - fonts.width(j.measure + " (log scale)", small) - L.px(20);
  for (const char* caption : {"bars: faces in their colours, height = share of the vertices; grey: all interior points",
                              "bars: faces, height = share of vertices; grey: interior points", "grey: interior points"})
    if (fonts.width(caption, small) <= room) {
      fonts.draw(image, right - fonts.width(caption, small), base + L.px(38), caption, small, dim_colour);
      break;
    }

  // Thresholds: lines first, then their labels on a patch of background.
  struct Label {
    int x, y, w;
    std::string text;
    Rgb colour;
  };
  std::vector<Label> labels;
  const auto mark = [&](double value, const std::string& label, Rgb c, double dash, int row) {
    const double mx = to_x(lg(value));
    if (mx < left || mx > right) return;
    draw_segment(image, mx, top - L.px(4), mx, base, c, L.f * 2.5, dash);
    const int tw = fonts.width(label, small);
    const int lx = mx + L.px(6) + tw < right ? static_cast<int>(mx) + L.px(6) : static_cast<int>(mx) - L.px(6) - tw;
    labels.push_back({lx, top + L.px(4) + row * L.px(18), tw, label, c});
  };
  if (j.threshold.automatic && std::abs(j.threshold.otsu - j.threshold.value) > 1e-12 * j.threshold.value &&
      j.threshold.otsu > 0)
    mark(j.threshold.otsu, "Otsu (before clamping)", dim_colour, L.f * 4, 2);
  if (j.patch_factor > 0) mark(j.patch_factor * threshold, fmt::format("rough patches > {}×", number(j.patch_factor)), Rgb{200, 200, 200}, L.f * 7, 1);
  mark(threshold, fmt::format("{} = {}{}", j.symbol, number(threshold), j.threshold.weak ? " — weak split" : ""),
       j.threshold.weak ? amber : Rgb{255, 255, 255}, 0, 0);
  for (const Label& label : labels) {
    fill_rect(image, label.x - L.px(3), label.y - L.px(13), label.w + L.px(6), L.px(17), tile_background);
    fonts.draw(image, label.x, label.y, label.text, small, label.colour);
  }
}

/// The legend: colour keys, counts, fracture share, thresholds, scale bar.
void draw_legend(Image& image, text::Fonts& fonts, const Layout& L, int x, int y, int w, int h, const Mesh& mesh,
                 const SegmentResult& r, const ResultContext& c, const PictureMesh& j, double scale) {
  fill_rect(image, x, y, w, h, tile_background);
  const int body = L.px(16), small = L.px(14), line = L.px(24);
  int ty = y + L.px(28);
  const int tx = x + L.px(14);
  const auto swatch = [&](int sx, int sy, Rgb col) { fill_rect(image, sx, sy - L.px(12), L.px(16), L.px(14), col); };

  // Face colour keys: a few colours of each type, as the views use them.
  int kx = tx;
  for (int k = 0; k < 4; ++k) swatch(kx + k * L.px(18), ty, face_colour(k, true));
  kx = fonts.draw(image, kx + 4 * L.px(18) + L.px(6), ty, "fracture faces", body, text_colour) + L.px(22);
  for (int k = 0; k < 4; ++k) swatch(kx + k * L.px(18), ty, face_colour(k, false));
  fonts.draw(image, kx + 4 * L.px(18) + L.px(6), ty, "original faces", body, text_colour);
  ty += line;
  int lx = tx;
  for (const auto& [kind, label] : {std::pair{LineKind::outline, "outline (original | fracture)"},
                                   std::pair{LineKind::fracture_ridge, "fracture ridge"},
                                   std::pair{LineKind::crease, "crease"}}) {
    const int ly = ty - L.px(5);
    if (kind == LineKind::outline) fill_rect(image, lx, ly - L.px(3), L.px(34), L.px(6), Rgb{20, 20, 20});
    else fill_rect(image, lx, ly - L.px(3), L.px(34), L.px(6), Rgb{90, 94, 102});
    fill_rect(image, lx, ly - L.px(1), L.px(34), L.px(3), line_colour(kind));
    lx = fonts.draw(image, lx + L.px(42), ty, label, body, text_colour) + L.px(22);
  }
  ty += line + L.px(8);

  std::size_t fracture_faces = 0;
  double fracture_area = 0, area = 0;
  for (auto f : r.fracture) fracture_faces += f;
  for (const FaceDescriptor& d : r.faces) area += d.area, fracture_area += d.fracture ? d.area : 0;
  std::array<std::size_t, 3> kinds{};
  for (const EdgeLine& l : r.lines) ++kinds[static_cast<int>(l.kind)];
  const std::vector<std::string> lines = {
      fmt::format("{} vertices, {} triangles", thousands(mesh.vertex_count()), thousands(mesh.triangle_count())),
      fmt::format("{} faces: {} fracture, {} original", r.labels.count, fracture_faces,
                  static_cast<std::size_t>(r.labels.count) - fracture_faces),
      fmt::format("fracture share: {:.1f} % of the surface area", area > 0 ? 100 * fracture_area / area : 0.0),
      fmt::format("{} edge lines: {} outline, {} fracture ridge, {} crease", r.lines.size(), kinds[0], kinds[1], kinds[2]),
      fmt::format("faces judged by the {}: {} = {} ({}), τ = {}", j.measure, j.symbol, number(j.threshold.value),
                  j.threshold.automatic ? fmt::format("automatic, separability {:.2f}", j.threshold.separability)
                                        : "given",
                  number(c.params.face_types.tau)),
  };
  for (const std::string& s : lines) {
    fonts.draw(image, tx, ty, s, body, text_colour);
    ty += line;
  }
  if (r.fit_threshold)
    fonts.draw(image, tx, ty, fmt::format("ϖ on e_k,r (cylinder rule) = {} ({})", number(r.threshold.value),
                                           r.threshold.automatic ? "automatic" : "given"),
               body, text_colour);
  ty += line;
  if (r.warnings.empty()) fonts.draw(image, tx, ty, "no warnings", body, dim_colour);
  else fonts.draw(image, tx, ty, fmt::format("{} warning{} (top of the sheet)", r.warnings.size(), r.warnings.size() > 1 ? "s" : ""), body, amber);

  // Scale bar: a round length about a sixth of a tile.
  if (scale > 0) {
    const double target = L.tile / 6.0 / scale;
    const double p10 = std::pow(10.0, std::floor(std::log10(target)));
    double length = p10;
    for (double m : {2.0, 5.0, 10.0})
      if (m * p10 <= target) length = m * p10;
    const int bar = static_cast<int>(std::lround(length * scale));
    const int by = y + h - L.px(22);
    fill_rect(image, tx, by - L.px(4), bar, L.px(4), text_colour);
    fill_rect(image, tx, by - L.px(10), L.px(2), L.px(10), text_colour);
    fill_rect(image, tx + bar - L.px(2), by - L.px(10), L.px(2), L.px(10), text_colour);
    fonts.draw(image, tx + bar + L.px(10), by, fmt::format("{} (mesh units; every view at one scale)", number(length)),
               small, dim_colour);
  }
}

}  // namespace

Eigen::Vector2d SheetView::project(const Vec3& p) const {
  const Eigen::Vector3d s = axes * (p.cast<double>() - centre);
  return origin + scale * s.head<2>();
}

double SheetView::depth(const Vec3& p) const { return axes.row(2).dot(p.cast<double>() - centre); }

std::vector<SheetView> principal_views(const Mesh& mesh) { return principal_views(principal_frame(mesh)); }

std::array<std::uint8_t, 3> line_colour(LineKind kind) {
  switch (kind) {
    case LineKind::outline: return {255, 255, 255};
    case LineKind::fracture_ridge: return {18, 18, 18};
    case LineKind::crease: return {255, 64, 214};
  }
  return {255, 255, 255};
}

namespace {

/// The sizes an image of the pictures may have: a width or size that is
/// not would ask for gigabytes (or a negative size) before drawing a pixel.
constexpr int kMaxSheetWidth = 16000, kMaxThumbnail = 4096;

void require_sheet_width(int width) {
  if (width > kMaxSheetWidth)
    throw InvalidParams(fmt::format("render: sheet width {} is more than {} pixels", width, kMaxSheetWidth));
}

void require_thumbnail_size(int size) {
  if (size < 1 || size > kMaxThumbnail)
    throw InvalidParams(fmt::format("render: thumbnail size {} is not in 1…{} pixels", size, kMaxThumbnail));
}

}  // namespace

RenderedSheet render_sheet(const Mesh& mesh, const SegmentResult& r, const ResultContext& c,
                           const RenderOptions& options) {
  require_sheet_width(options.width);
  return render_sheet(picture_mesh(mesh, r, &c.params), mesh, r, c, options);
}

RenderedSheet render_sheet(const PictureMesh& picture, const Mesh& mesh, const SegmentResult& r,
                           const ResultContext& c, const RenderOptions& options) {
  require_sheet_width(options.width);
  text::Fonts fonts;
  Layout L;
  const int width = std::max(400, options.width);
  L.f = width / 1600.0;
  L.pad = L.px(14);
  L.header = L.px(58);
  L.banner_line = L.px(30);
  L.tile = (width - 4 * L.pad) / 3;
  L.bottom = L.px(300);
  const int banner = r.warnings.empty() ? 0 : static_cast<int>(r.warnings.size()) * L.banner_line + L.pad;
  const int views_y = L.header + banner;
  const int bottom_y = views_y + 2 * L.tile + 2 * L.pad;
  const int height = bottom_y + L.bottom + L.pad;

  RenderedSheet sheet;
  sheet.image = Image(width, height, sheet_background);
  Image& image = sheet.image;

  sheet.views = picture.views;
  for (std::size_t k = 0; k < sheet.views.size(); ++k) {
    sheet.views[k].size = L.tile;
    sheet.views[k].x = L.pad + static_cast<int>(k % 3) * (L.tile + L.pad);
    sheet.views[k].y = views_y + static_cast<int>(k / 3) * (L.tile + L.pad);
  }
  const std::vector<std::uint8_t> used = used_vertices(picture.mesh);
  const int caption = L.px(28);
  fit_views(sheet.views, picture, used, L.px(14), caption);
  const double extent = sheet.views[0].scale > 0 ? L.tile / sheet.views[0].scale : 1;
  const raster::Scene scene = make_scene(picture, r, 2.0 * std::max(0.75, L.f), extent);
  tbb::enumerable_thread_specific<raster::Workspace> workspaces;
  tbb::parallel_for(std::size_t{0}, sheet.views.size(), [&](std::size_t k) {
    raster::draw_view(scene, sheet.views[k], image, supersample, tile_background, workspaces.local());
  });
  for (const SheetView& v : sheet.views)
    fonts.draw(image, v.x + L.px(10), v.y + L.px(22), v.name, L.px(15), dim_colour);

  // Header and warnings.
  const std::string name = c.input.filename().string();
  fonts.draw(image, L.pad, L.px(40), name, L.px(28), text_colour, text::Weight::bold);
  const std::string credit = std::string("sherd ") + version + " · sherd segment --render";
  fonts.draw(image, width - L.pad - fonts.width(credit, L.px(14)), L.px(40), credit, L.px(14), dim_colour);
  for (std::size_t k = 0; k < r.warnings.size(); ++k) {
    const int by = L.header + static_cast<int>(k) * L.banner_line;
    fill_rect(image, L.pad, by, width - 2 * L.pad, L.banner_line, Rgb{92, 64, 20});
    fonts.draw(image, L.pad + L.px(12), by + L.px(21), "⚠ warning: " + r.warnings[k], L.px(16), amber);
  }

  const int legend_w = (width - 3 * L.pad) / 2;
  draw_legend(image, fonts, L, L.pad, bottom_y, legend_w, L.bottom, mesh, r, c, picture, sheet.views[0].scale);
  draw_plot(image, fonts, L, 2 * L.pad + legend_w, bottom_y, width - 3 * L.pad - legend_w, L.bottom, r, picture);
  return sheet;
}

Image render_thumbnail(const Mesh& mesh, const SegmentResult& r, int size) {
  require_thumbnail_size(size);
  return render_thumbnail(picture_mesh(mesh, r), r, size);
}

Image render_thumbnail(const PictureMesh& picture, const SegmentResult& r, int size) {
  require_thumbnail_size(size);
  std::vector<SheetView> views{picture.views.front()};
  views[0].size = size;
  fit_views(views, picture, used_vertices(picture.mesh), std::max(2, size / 32), 0);
  const double extent = views[0].scale > 0 ? size / views[0].scale : 1;
  const raster::Scene scene = make_scene(picture, r, std::max(1.0, size / 256.0), extent);
  Image image(size, size, tile_background);
  raster::Workspace workspace;
  raster::draw_view(scene, views[0], image, supersample, tile_background, workspace);
  return image;
}

fs::path write_render(const fs::path& outdir, const Mesh& mesh, const SegmentResult& r, const ResultContext& c,
                      const RenderOptions& options) {
  const fs::path path = outdir / (c.input.stem().string() + ".png");
  write_png(path, render_sheet(mesh, r, c, options).image);
  return path;
}

}  // namespace sherd
