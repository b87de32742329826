// OUTDIR/index.html and the thumbnails it shows (write_index.h).
#include "sherd/report/write_index.h"

#include "sherd/io/write_mesh.h"

#include "html_escape.h"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

namespace sherd {
namespace {

/// A relative URL for a file below the index's folder: every byte but the
/// unreserved ones and the folder separator percent-encoded.
std::string href(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || std::string_view("-._~/").find(static_cast<char>(c)) != std::string_view::npos) out += static_cast<char>(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

constexpr std::string_view style = R"(
  :root { color-scheme: dark; }
  body { margin: 0; padding: 16px 20px; background: #1c1f24; color: #e8eaed;
         font: 14px/1.4 "DejaVu Sans", system-ui, sans-serif; }
  h1 { font-size: 20px; margin: 0 0 4px; }
  p { color: #a0a6b0; margin: 0 0 14px; }
  table { border-collapse: collapse; }
  th { text-align: left; color: #a0a6b0; font-weight: normal; padding: 4px 12px 4px 0; border-bottom: 1px solid #444; }
  td { padding: 6px 12px 6px 0; vertical-align: middle; border-bottom: 1px solid #2c3037; }
  td.n { text-align: right; font-variant-numeric: tabular-nums; }
  img { display: block; width: 128px; height: 128px; background: #2c3037; }
  a { color: #8ab4f8; }
  .warning { color: #ffba49; }
  .error { color: #ff7b72; }
)";

}  // namespace

IndexEntry failed_entry(const std::filesystem::path& input, std::string error) {
  IndexEntry entry;
  entry.name = input.filename().string();
  entry.error = std::move(error);
  return entry;
}

std::filesystem::path write_index(const std::filesystem::path& outdir, std::vector<IndexEntry> entries) {
  // Failures first, then warnings, each group by name.
  const auto rank = [](const IndexEntry& e) { return !e.error.empty() ? 0 : !e.warnings.empty() ? 1 : 2; };
  std::stable_sort(entries.begin(), entries.end(), [&](const IndexEntry& a, const IndexEntry& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a.name < b.name;
  });
  std::size_t failed = 0, warned = 0;
  for (const IndexEntry& e : entries) failed += !e.error.empty(), warned += e.error.empty() && !e.warnings.empty();
  std::string page = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>sherd: {} fragments</title>\n"
      "<style>{}</style>\n</head>\n<body>\n<h1>{} fragments</h1>\n<p>{} failed, {} with warnings (listed first). "
      "Click a name for its 3D page or sheet.</p>\n<table>\n<tr><th></th><th>fragment</th><th>vertices</th>"
      "<th>faces</th><th>fracture faces</th><th>fracture share</th><th>edge lines</th><th>warnings</th></tr>\n",
      entries.size(), style, entries.size(), failed, warned);
  for (const IndexEntry& e : entries) {
    if (!e.error.empty()) {
      page += fmt::format("<tr><td></td><td>{}</td><td colspan=\"6\" class=\"error\">{}</td></tr>\n", html_escape(e.name),
                          html_escape(e.error));
      continue;
    }
    const std::string link = href(e.link);
    std::string warnings;
    for (const std::string& w : e.warnings) warnings += fmt::format("<div class=\"warning\">⚠ {}</div>", html_escape(w));
    page += fmt::format(
        "<tr><td><a href=\"{}\"><img src=\"{}\" alt=\"\" loading=\"lazy\"></a></td><td><a href=\"{}\">{}</a></td>"
        "<td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{:.0f} %</td>"
        "<td class=\"n\">{}</td><td>{}</td></tr>\n",
        link, href(e.thumbnail), link, html_escape(e.name), e.vertices, e.faces, e.fracture_faces,
        100 * e.fracture_area_share, e.lines, warnings);
  }
  page += "</table>\n</body>\n</html>\n";
  const std::filesystem::path path = outdir / "index.html";
  write_file_atomically(path, [&](std::ostream& out) { out << page; });
  return path;
}

}  // namespace sherd
