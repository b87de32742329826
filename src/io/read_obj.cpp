// OBJ reader (Wavefront): `v` and `f` records are all a triangle mesh needs.
// `v` takes its first three numbers, as double (a w or per-vertex colour
// after them is ignored); `f` takes the vertex part of each corner, in any of the forms
// v, v/vt, v/vt/vn, v//vn, with negative indices counting back from the last
// vertex defined so far. Everything else (vn, vt, l, p, g, o, s, usemtl,
// mtllib, comments) is skipped. Lines are found with memchr and numbers read
// with std::from_chars in place, so a million-vertex scan reads in a few
// hundred milliseconds.
#include <fmt/format.h>

#include <cstring>
#include <limits>

#include "readers.h"

namespace sherd::readers {
namespace {

/// Parses the three coordinates of a `v` line from p (after the keyword).
Eigen::Vector3d parse_vertex(const char* begin, const char* p, const char* eol, const std::filesystem::path& name) {
  Eigen::Vector3d position;
  for (int axis = 0; axis < 3; ++axis) {
    p = skip_blanks(p, eol);
    if (p == eol)
      throw InvalidInput(name, fmt::format("line {}: vertex needs three coordinates", line_number(begin, p)));
    double value = 0;
    const char* after = parse_field(p, eol, value);
    if (after == nullptr) throw_malformed(name, begin, p, eol, "vertex coordinate");
    position[axis] = value;
    p = after;
  }
  return position;
}

/// Parses the corners of an `f` line from p (after the keyword) into mesh.
void parse_face(const char* begin, const char* p, const char* eol, ParsedMesh& mesh,
                const std::filesystem::path& name) {
  const auto defined = static_cast<std::int64_t>(mesh.double_positions.size());
  for (p = skip_blanks(p, eol); p != eol; p = skip_blanks(p, eol)) {
    std::int64_t index = 0;
    const char* after = parse_number(p, eol, index);
    if (after == nullptr || (after != eol && !is_space(*after) && *after != '/'))
      throw_malformed(name, begin, p, eol, "face corner");
    if (index == 0)
      throw InvalidInput(name,
                         fmt::format("line {}: vertex index 0 (OBJ counts from 1)", line_number(begin, p)));
    const std::int64_t zero_based = index > 0 ? index - 1 : defined + index;
    if (zero_based < 0)
      throw InvalidInput(name,
                         fmt::format("line {}: relative vertex index {} reaches before the first vertex",
                                     line_number(begin, p), index));
    if (zero_based > std::numeric_limits<std::uint32_t>::max())
      throw InvalidInput(name,
                         fmt::format("line {}: vertex index {} is too large", line_number(begin, p), index));
    mesh.add_corner(static_cast<std::uint32_t>(zero_based));
    p = token_end(after, eol);
  }
  mesh.end_face(name);
}

}  // namespace

ParsedMesh parse_obj(std::string_view bytes, const std::filesystem::path& name) {
  ParsedMesh mesh;
  mesh.format = "obj";
  const char* const begin = bytes.data();
  const char* const end = begin + bytes.size();
  // Room for a vertex and a triangle per 16 bytes, more than scans need (a
  // `v` line takes about 30): reserving address space costs nothing, only
  // the pages written do, and it spares copying while the arrays grow.
  reserve_large(mesh.double_positions, bytes.size() / 16 + 1);
  reserve_large(mesh.triangles, bytes.size() / 16 + 1);
  for (const char* p = begin; p != end;) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) eol = end;
    const char* keyword = skip_blanks(p, eol);
    const char* after = token_end(keyword, eol);
    if (after - keyword == 1 && *keyword == 'v')
      push_back_large(mesh.double_positions, parse_vertex(begin, after, eol, name));
    else if (after - keyword == 1 && *keyword == 'f')
      parse_face(begin, after, eol, mesh, name);
    p = eol == end ? end : eol + 1;
  }
  mesh.file_vertices = mesh.double_positions.size();
  return mesh;
}

}  // namespace sherd::readers
