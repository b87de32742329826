// What the per-format mesh parsers share, private to src/io.
//
// Each parser (PLY, OBJ, OFF, STL) turns the file's bytes into a ParsedMesh:
// positions in file order and the faces fan-triangulated as they are read
// (polygons whose fan folds are triangulated again once positions are known).
// Cleaning (index and coordinate checks, dropping degenerate triangles) is
// done once for all formats in read_mesh.cpp, so every format answers bad
// input with the same messages. The text helpers here let the ascii parsers read numbers with
// std::from_chars straight from the file buffer, without iostreams or
// per-token allocation.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "sherd/errors.h"
#include "sherd/io/read_mesh.h"
#include "sherd/mesh.h"

namespace sherd::readers {

/// Asks the kernel to back the 2 MiB pages inside [data, data + bytes) with
/// transparent huge pages before they are first written. Reading a large mesh
/// is otherwise dominated by faults on fresh 4 KiB pages (about 10 µs each on
/// the virtual machine it was measured on: 270 ms per 100 MB, against 10 ms
/// with huge pages). Does nothing where the hint is not supported.
void prefer_huge_pages(const void* data, std::size_t bytes);

/// Reserves room for `count` items and gives the room prefer_huge_pages.
template <class T>
void reserve_large(std::vector<T>& items, std::size_t count) {
  items.reserve(count);
  prefer_huge_pages(items.data(), items.capacity() * sizeof(T));
}

/// Doubles the storage of `items` through reserve_large.
template <class T>
[[gnu::noinline]] void grow_large(std::vector<T>& items) {
  reserve_large(items, std::max<std::size_t>(2 * items.capacity(), 1024));
}

/// push_back whose storage, when it has to grow, doubles through reserve_large.
template <class T>
[[gnu::always_inline]] inline void push_back_large(std::vector<T>& items, const T& item) {
  if (items.size() == items.capacity()) [[unlikely]]
    grow_large(items);
  items.push_back(item);
}

/// A mesh as a file stores it, before cleaning: positions in file order, as
/// float or as double, and the faces fan-triangulated as they are read,
/// their indices not yet checked.
/// Float positions: binary PLY whose coordinates are float or narrower,
/// binary STL. Double: the text formats (their decimals parse to the
/// nearest double) and PLY coordinates typed double, int or uint (which
/// float cannot all hold).
/// Triangles are stored directly (no polygon array) because at a million
/// vertices every extra array costs more in fresh-page faults than in copying.
struct ParsedMesh : RawMesh {
  std::string format;  ///< CleaningReport::format
  std::size_t faces = 0;            ///< polygons as stored
  std::size_t file_vertices = 0;    ///< as stored; STL: three per facet
  std::size_t welded_vertices = 0;  ///< STL corners merged into an earlier one
  std::map<std::string, std::vector<double>> vertex_properties;

  /// Adds a face of exactly three corners.
  void add_triangle(const Triangle& triangle) {
    push_back_large(triangles, triangle);
    ++faces;
  }

  /// Adds the next corner of the face being read; from the third corner on,
  /// each one closes a triangle of the fan around the first corner.
  void add_corner(std::uint32_t corner) {
    if (fan_corners_ == 0)
      fan_first_ = corner;
    else if (fan_corners_ >= 2)
      push_back_large(triangles, Triangle{fan_first_, fan_last_, corner});
    fan_last_ = corner;
    ++fan_corners_;
  }

  /// Closes the face whose corners add_corner received.
  /// \throw InvalidInput when it has fewer than three corners.
  void end_face(const std::filesystem::path& name);

  /// Triangulates again, by ear clipping in its plane and into the same
  /// triangle slots, every polygon whose fan would fold: one with a reflex
  /// corner (read_polygons.cpp). A polygon with a corner out of range is
  /// left for cleaning to report.
  void triangulate_polygons(std::span<const Vec3> vertex_positions);

  /// The number in the file of the face that triangle t comes from.
  [[nodiscard]] std::size_t face_of(std::size_t triangle) const;

 private:
  /// A face of more than three corners: its triangles are [first, end).
  struct Polygon {
    std::size_t face, first, end;
  };
  std::vector<Polygon> polygons_;
  std::uint32_t fan_first_ = 0;
  std::uint32_t fan_last_ = 0;
  std::size_t fan_corners_ = 0;
};

ParsedMesh parse_ply(std::string_view bytes, const std::filesystem::path& name);
ParsedMesh parse_obj(std::string_view bytes, const std::filesystem::path& name);
ParsedMesh parse_off(std::string_view bytes, const std::filesystem::path& name);
/// Binary when the size is 84 + 50·n for the facet count n in the header,
/// ascii when the file starts with "solid", otherwise binary (and truncated).
ParsedMesh parse_stl(std::string_view bytes, const std::filesystem::path& name);

/// Whether the size is 84 + 50·n for the facet count n at byte 80 (binary STL).
bool has_binary_stl_size(std::string_view bytes);
/// Whether the first word of the text is "solid" (ascii STL).
bool starts_with_solid(std::string_view bytes);

/// Space, tab, carriage return, vertical tab, form feed: blanks within a line.
constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// A blank or a line feed.
constexpr bool is_space(char c) { return is_blank(c) || c == '\n'; }

/// Moves p over blanks, stopping at a line feed or at end.
inline const char* skip_blanks(const char* p, const char* end) {
  while (p != end && is_blank(*p)) ++p;
  return p;
}

/// Moves p over blanks and line feeds.
inline const char* skip_spaces(const char* p, const char* end) {
  while (p != end && is_space(*p)) ++p;
  return p;
}

/// The end of the token starting at p (the next blank, line feed or end).
inline const char* token_end(const char* p, const char* end) {
  while (p != end && !is_space(*p)) ++p;
  return p;
}

/// Parses a number of type T at p (a leading '+' allowed, as some writers put
/// one). Returns the position after it, or nullptr when p does not start with
/// a number of that type; the caller decides what may follow. A floating
/// value beyond T's range reads as a cast would give it (0 or infinity).
template <class T>
const char* parse_number(const char* p, const char* end, T& value) {
  if (p != end && *p == '+' && end - p > 1 && p[1] != '-') ++p;
  auto [after, error] = std::from_chars(p, end, value);
  if constexpr (std::is_floating_point_v<T>) {
    if (error == std::errc::result_out_of_range) {
      long double wide = 0;
      const auto [wide_after, wide_error] = std::from_chars(p, end, wide);
      if (wide_error == std::errc{}) value = static_cast<T>(wide);
      after = wide_after;
      error = wide_error;
    }
  }
  return error == std::errc{} ? after : nullptr;
}

/// parse_number for a whitespace-separated field: the number must end at a
/// blank, a line feed or the end of the text.
template <class T>
const char* parse_field(const char* p, const char* end, T& value) {
  const char* after = parse_number(p, end, value);
  return after != nullptr && (after == end || is_space(*after)) ? after : nullptr;
}

/// "1 face", "2 faces": a count with its noun for messages.
std::string counted(std::uint64_t count, std::string_view singular, std::string_view plural);

/// 1-based number of the line holding position p of text starting at begin.
std::size_t line_number(const char* begin, const char* p);

/// The token at p, shortened, quoted and made printable for a message.
std::string quote_token(const char* p, const char* end);

/// Throws InvalidInput "line N: malformed WHAT 'TOKEN'" for the token at p of
/// the text that starts at begin.
[[noreturn]] void throw_malformed(const std::filesystem::path& name, const char* begin, const char* p,
                                  const char* end, std::string_view what);

}  // namespace sherd::readers
