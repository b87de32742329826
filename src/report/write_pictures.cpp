#include "sherd/report/write_pictures.h"

#include "picture_mesh.h"
#include "sherd/io/write_mesh.h"
#include "sherd/report/write_html.h"

#include <ostream>

namespace sherd {

IndexEntry write_pictures(const std::filesystem::path& base, const std::filesystem::path& outdir, const Mesh& mesh,
                          const SegmentResult& r, const ResultContext& c, const PictureOptions& options) {
  // Links in the index are relative to its folder.
  const std::string stem = base.lexically_relative(outdir).string();
  const auto file = [&](const char* suffix) { return std::filesystem::path(base.string() + suffix); };
  IndexEntry entry;
  entry.name = c.input.filename().string();
  entry.link = options.html ? stem + ".html" : options.png ? stem + ".png" : stem + ".json";
  entry.vertices = mesh.vertex_count();
  entry.faces = static_cast<std::size_t>(std::max(0, r.labels.count));
  for (auto f : r.fracture) entry.fracture_faces += f;
  entry.lines = r.lines.size();
  double area = 0, fracture = 0;
  for (const FaceDescriptor& d : r.faces) area += d.area, fracture += d.fracture ? d.area : 0;
  entry.fracture_area_share = area > 0 ? fracture / area : 0;
  entry.warnings = r.warnings;
  if (!options.png && !options.html && !options.thumbnail) return entry;
  if (options.html) require_html_viewer();

  const PictureMesh picture = picture_mesh(mesh, r, &c.params);
  if (options.png) write_png(file(".png"), render_sheet(picture, mesh, r, c, options.render).image);
  if (options.html) {
    const std::string page = result_page(picture, mesh, r, c);
    write_file_atomically(file(".html"), [&](std::ostream& out) { out << page; });
  }
  if (options.thumbnail) {
    entry.thumbnail = stem + ".thumb.png";
    write_png(file(".thumb.png"), render_thumbnail(picture, r, 256));
  }
  return entry;
}

}  // namespace sherd
