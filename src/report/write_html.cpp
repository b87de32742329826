// NAME.html (write_html.h): the report and the mesh packed into the page
// template, with the bundled viewer script, all embedded at build time.
#include "sherd/report/write_html.h"

#include "html_escape.h"
#include "picture_mesh.h"
#include "sherd/errors.h"
#include "sherd/io/write_mesh.h"
#include "sherd/report/render_png.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace sherd {
namespace viewer {
extern const std::string_view script, page;  // build/web/viewer_embedded.cpp (cmake/viewer.cmake)
}

namespace {

/// The page's binary arrays, appended one after another (layout: viewer.js).
class Blob {
 public:
  std::size_t offset() const { return bytes_.size(); }
  /// `values` in byte planes: all first bytes, then all second bytes, …
  template <class T>
  std::size_t planar(const std::vector<T>& values) {
    const std::size_t at = offset(), n = values.size();
    bytes_.resize(at + n * sizeof(T));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t b = 0; b < sizeof(T); ++b)
        bytes_[at + b * n + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(values[i]) >> (8 * b));
    return at;
  }
  std::size_t raw(const std::vector<std::uint8_t>& values) {
    const std::size_t at = offset();
    bytes_.insert(bytes_.end(), values.begin(), values.end());
    return at;
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

std::uint32_t zigzag(std::int64_t d) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(d << 1) ^ static_cast<std::uint64_t>(d >> 63));
}

/// zlib stream of `bytes` (what DecompressionStream("deflate") reads).
std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& bytes) {
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::vector<std::uint8_t> out(size);
  // Level 4: within a few per cent of the best size here, at half the time of 6.
  if (compress2(out.data(), &size, bytes.data(), static_cast<uLong>(bytes.size()), 4) != Z_OK)
    throw Error("cannot compress the page's mesh");
  out.resize(size);
  return out;
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += alphabet[v >> 18], out += alphabet[(v >> 12) & 63], out += alphabet[(v >> 6) & 63], out += alphabet[v & 63];
  }
  if (i < bytes.size()) {
    const std::uint32_t v = (bytes[i] << 16) | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0);
    out += alphabet[v >> 18], out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// JSON that can sit inside a <script> element: "</" never appears. Bytes of
/// file names that are not UTF-8 become U+FFFD, as in the JSON report.
std::string script_json(const nlohmann::json& value) {
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

void replace_once(std::string& text, std::string_view placeholder, std::string_view value) {
  const std::size_t at = text.find(placeholder);
  if (at == std::string::npos) throw Error(fmt::format("page template lacks {}", placeholder));
  text.replace(at, placeholder.size(), value);
}

}  // namespace

bool html_viewer_available() { return !viewer::script.empty() && !viewer::page.empty(); }

void require_html_viewer() {
  if (!html_viewer_available())
    throw Error("this sherd was built without the 3D viewer (web/node_modules was missing: run scripts/setup.sh "
                "and rebuild) and cannot write --html");
}

std::string result_page(const Mesh& input, const SegmentResult& r, const ResultContext& c) {
  require_html_viewer();
  return result_page(picture_mesh(input, r, &c.params), input, r, c);
}

std::string result_page(const PictureMesh& judged, const Mesh& input, const SegmentResult& r, const ResultContext& c) {
  require_html_viewer();
  using nlohmann::json;
  // Everything in the page is in the Morton order (picture_mesh.h): it
  // compresses best, and the browser's buffers are coherent.
  const Mesh& mesh = judged.mesh;
  const std::size_t n = mesh.vertex_count(), m = mesh.triangle_count();

  // Positions: 16 bits per axis over the bounding box, centred on it (the
  // browser works in float32; georeferenced scans lie far from the origin).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  if (n == 0) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d centre = 0.5 * (lo + hi), step = (hi - lo) / 65535.0;
  Blob blob;
  json buffers;
  {
    std::vector<std::uint16_t> delta(3 * n);
    for (int axis = 0; axis < 3; ++axis) {
      std::uint16_t previous = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double x = mesh.positions[i][axis];
        const auto q = static_cast<std::uint16_t>(step[axis] > 0 ? std::lround((x - lo[axis]) / step[axis]) : 0);
        delta[axis * n + i] = static_cast<std::uint16_t>(q - previous);
        previous = q;
      }
    }
    buffers["positions"] = blob.planar(std::vector<std::uint16_t>(delta.begin(), delta.begin() + n));
    blob.planar(std::vector<std::uint16_t>(delta.begin() + n, delta.begin() + 2 * n));
    blob.planar(std::vector<std::uint16_t>(delta.begin() + 2 * n, delta.end()));
  }
  {
    // Triangles, each turned to start at its smallest corner (orientation kept).
    std::vector<std::uint32_t> first(m), second(m), third(m);
    std::int64_t previous = 0;
    for (std::size_t t = 0; t < m; ++t) {
      const Triangle& in = mesh.triangles[t];
      std::array<std::int64_t, 3> v{in[0], in[1], in[2]};
      const auto smallest = std::min_element(v.begin(), v.end()) - v.begin();
      std::rotate(v.begin(), v.begin() + smallest, v.end());
      first[t] = zigzag(v[0] - previous), second[t] = zigzag(v[1] - v[0]), third[t] = zigzag(v[2] - v[0]);
      previous = v[0];
    }
    buffers["triangles"] = blob.planar(first);
    blob.planar(second);
    blob.planar(third);
  }
  {
    std::vector<std::uint32_t> face(n);
    for (std::size_t i = 0; i < n; ++i)
      face[i] = static_cast<std::uint32_t>(judged.labels.face_of_vertex[i] + 1);
    buffers["faces"] = blob.planar(face);
  }
  const double threshold = std::max(judged.threshold.value, 1e-30);
  const double q_lo = std::log10(threshold) - 2, q_hi = std::log10(threshold) + 2;
  {
    std::vector<std::uint8_t> rough(n, 0);
    if (judged.judged.size() == n)
      for (std::size_t i = 0; i < n; ++i) {
        const double lv = std::log10(std::max<double>(judged.judged[i], 1e-30));
        rough[i] = static_cast<std::uint8_t>(std::lround(std::clamp((lv - q_lo) / (q_hi - q_lo), 0.0, 1.0) * 255));
      }
    buffers["roughness"] = blob.raw(rough);
  }
  json lines = json::array();
  {
    std::vector<std::uint32_t> counts, deltas;
    for (std::size_t l = 0; l < r.lines.size(); ++l) {
      const EdgeLine& line = r.lines[l];
      counts.push_back(static_cast<std::uint32_t>(judged.lines[l].size()));
      std::int64_t previous = 0;
      for (const std::uint32_t v : judged.lines[l]) {
        deltas.push_back(zigzag(static_cast<std::int64_t>(v) - previous));
        previous = v;
      }
      lines.push_back({{"faces", {line.face_a, line.face_b}},
                       {"kind", to_string(line.kind)},
                       {"length", line.length},
                       {"closed", line.closed}});
    }
    buffers["line_counts"] = blob.planar(counts);
    buffers["line_vertices"] = blob.planar(deltas);
  }

  json report = result_report(input, r, c);
  report.erase("lines");  // in the binary part; the rest of the report as NAME.json has it
  json faces = json::array();
  double area = 0, fracture_area = 0;
  for (const FaceDescriptor& d : r.faces) {
    area += d.area, fracture_area += d.fracture ? d.area : 0;
    const auto colour = face_colour(d.id, d.fracture);
    faces.push_back({{"id", d.id},
                     {"type", d.fracture ? "fracture" : "original"},
                     {"vertices", d.vertex_count},
                     {"area", d.area},
                     {"normal", {d.mean_normal.x(), d.mean_normal.y(), d.mean_normal.z()}},
                     {"mean_roughness", d.mean_roughness},
                     {"judged_median", static_cast<std::size_t>(d.id) < judged.face_median.size()
                                           ? judged.face_median[static_cast<std::size_t>(d.id)]
                                           : 0.0f},
                     {"neighbours", d.neighbours},
                     {"boundary_length", d.boundary_length},
                     {"colour", colour}});
  }
  report.erase("faces");
  const std::vector<SheetView>& views = judged.views;
  // The page opens on the sheet's three-quarter view: the shape in depth.
  const SheetView& first = views.size() > 4 ? views[4] : views[0];
  const Eigen::Vector3d towards = first.axes.row(2).transpose(), up = -first.axes.row(1).transpose();
  json meta = {
      {"name", c.input.filename().string()},
      {"vertices", n},
      {"triangles", m},
      {"box", {{"lo", {lo.x() - centre.x(), lo.y() - centre.y(), lo.z() - centre.z()}},
               {"step", {step.x(), step.y(), step.z()}},
               {"centre", {centre.x() + judged.offset.x(), centre.y() + judged.offset.y(),
                           centre.z() + judged.offset.z()}}}},
      {"buffers", buffers},
      {"faces", faces},
      {"lines", lines},
      {"line_colours",
       {{"outline", line_colour(LineKind::outline)},
        {"fracture_ridge", line_colour(LineKind::fracture_ridge)},
        {"crease", line_colour(LineKind::crease)}}},
      {"roughness",
       {{"measure", judged.measure},
        {"symbol", judged.symbol},
        {"threshold", threshold},
        {"automatic", judged.threshold.automatic},
        {"separability", judged.threshold.separability},
        {"weak", judged.threshold.weak},
        {"q_lo", q_lo},
        {"q_hi", q_hi}}},
      {"fracture_area_share", area > 0 ? fracture_area / area : 0.0},
      {"view", {{"towards", {towards.x(), towards.y(), towards.z()}}, {"up", {up.x(), up.y(), up.z()}}}},
      {"report", report},
  };

  // Last placeholder first, so that no inserted text is searched.
  std::string page(viewer::page);
  replace_once(page, "@SCRIPT@", viewer::script);
  replace_once(page, "@DATA@", base64(deflate_bytes(blob.bytes())));
  replace_once(page, "@META@", script_json(meta));
  replace_once(page, "@TITLE@", html_escape(c.input.filename().string()));
  return page;
}

std::filesystem::path write_html(const std::filesystem::path& outdir, const Mesh& mesh, const SegmentResult& r,
                                 const ResultContext& c) {
  const std::filesystem::path path = outdir / (c.input.stem().string() + ".html");
  const std::string page = result_page(mesh, r, c);
  write_file_atomically(path, [&](std::ostream& out) { out << page; });
  return path;
}

}  // namespace sherd
