// OFF reader (Geomview's Object File Format, as Princeton's shape benchmark
// and many converters write it): the OFF header with its optional ST, C and N
// prefixes (texture coordinates, colours, normals), counts on the header line
// or the next one, one vertex per line and one polygon per line as
// `n i_1 … i_n`, coordinates read as double. What follows the coordinates or the indices on a line
// (normals, colours) is ignored, and '#' starts a comment anywhere. The 4OFF
// and nOFF variants (other dimensions) and binary OFF are refused by name.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "readers.h"

namespace sherd::readers {
namespace {

/// The lines of the text that hold something once comments are cut off.
class Lines {
 public:
  explicit Lines(std::string_view text) : begin_(text.data()), p_(begin_), end_(begin_ + text.size()) {}

  /// Moves to the next non-empty line; false at the end of the text.
  bool next() {
    while (p_ != end_) {
      const char* eol = static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
      if (eol == nullptr) eol = end_;
      const char* hash = static_cast<const char*>(std::memchr(p_, '#', static_cast<std::size_t>(eol - p_)));
      line_ = skip_blanks(p_, hash != nullptr ? hash : eol);
      line_end_ = hash != nullptr ? hash : eol;
      p_ = eol == end_ ? end_ : eol + 1;
      if (line_ != line_end_) return true;
    }
    return false;
  }

  const char* text_begin() const { return begin_; }
  const char* line() const { return line_; }
  const char* line_end() const { return line_end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  const char* line_ = nullptr;
  const char* line_end_ = nullptr;
};

/// Reads `count` numbers of type T from the current line into `out`, starting
/// at p; returns the position after the last one.
template <class T>
const char* read_fields(Lines& lines, const char* p, std::size_t count, T* out, std::string_view what,
                        const std::filesystem::path& name) {
  for (std::size_t i = 0; i < count; ++i) {
    p = skip_blanks(p, lines.line_end());
    if (p == lines.line_end())
      throw InvalidInput(
          name, fmt::format("line {}: {} has too few numbers", line_number(lines.text_begin(), p), what));
    const char* after = parse_field(p, lines.line_end(), out[i]);
    if (after == nullptr) throw_malformed(name, lines.text_begin(), p, lines.line_end(), what);
    p = after;
  }
  return p;
}

/// Checks a header keyword ending in OFF: [ST][C][N]OFF, refusing other
/// variants by name.
void check_keyword(std::string_view keyword, const std::filesystem::path& name) {
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  for (std::string_view part : {"ST", "C", "N"})
    if (prefix.starts_with(part)) prefix.remove_prefix(part.size());
  if (!prefix.empty()) throw InvalidInput(name, fmt::format("unsupported OFF variant '{}'", keyword));
}

}  // namespace

ParsedMesh parse_off(std::string_view bytes, const std::filesystem::path& name) {
  Lines lines(bytes);
  if (!lines.next()) throw InvalidInput(name, "not an OFF file (no OFF header)");
  const char* p = lines.line();
  const char* keyword_end = token_end(p, lines.line_end());
  const std::string_view keyword(p, static_cast<std::size_t>(keyword_end - p));
  if (keyword.size() < 3 || !keyword.ends_with("OFF"))
    throw InvalidInput(name, "not an OFF file (it does not start with OFF)");
  check_keyword(keyword, name);
  p = skip_blanks(keyword_end, lines.line_end());
  if (std::string_view(p, static_cast<std::size_t>(lines.line_end() - p)).starts_with("BINARY"))
    throw InvalidInput(name, "binary OFF is not supported");
  if (p == lines.line_end()) {
    if (!lines.next()) throw InvalidInput(name, "OFF header has no vertex and face counts");
    p = lines.line();
  }
  std::uint64_t counts[2] = {};
  read_fields(lines, p, 2, counts, "OFF header", name);
  const auto [vertex_count, face_count] = counts;
  if (vertex_count > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput(
        name, fmt::format("header promises {} vertices, more than 32-bit indices can address", vertex_count));

  ParsedMesh mesh;
  mesh.format = "off";
  // A vertex line takes at least 6 bytes, a face line at least 8.
  reserve_large(mesh.double_positions, std::min<std::uint64_t>(vertex_count, lines.remaining() / 6 + 1));
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (!lines.next())
      throw InvalidInput(name, fmt::format("truncated: header promises {}, file ends after {}",
                                           counted(vertex_count, "vertex", "vertices"), v));
    double xyz[3];
    read_fields(lines, lines.line(), 3, xyz, "vertex", name);
    push_back_large(mesh.double_positions, Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
  }
  reserve_large(mesh.triangles, std::min<std::uint64_t>(face_count, lines.remaining() / 8 + 1));
  for (std::size_t f = 0; f < face_count; ++f) {
    if (!lines.next())
      throw InvalidInput(name, fmt::format("truncated: header promises {}, file ends after {}",
                                           counted(face_count, "face", "faces"), f));
    std::uint64_t corners = 0;
    p = read_fields(lines, lines.line(), 1, &corners, "face", name);
    // Each index needs at least two characters of the line.
    if (corners > static_cast<std::size_t>(lines.line_end() - p) / 2)
      throw InvalidInput(name, fmt::format("line {}: face has too few numbers",
                                           line_number(lines.text_begin(), lines.line())));
    for (std::uint64_t c = 0; c < corners; ++c) {
      std::uint64_t index = 0;
      p = read_fields(lines, p, 1, &index, "face", name);
      if (index > std::numeric_limits<std::uint32_t>::max())
        throw corner_out_of_range(name, f, index, mesh.double_positions.size());
      mesh.add_corner(static_cast<std::uint32_t>(index));
    }
    mesh.end_face(name);
  }
  mesh.file_vertices = mesh.double_positions.size();
  return mesh;
}

}  // namespace sherd::readers
