// STL reader, binary (float coordinates) and ascii (read as double). STL
// stores every facet with its own three corners, so corners are welded by
// exact position (docs/method.md, stage 0): a hash table keyed on the three coordinates'
// bit patterns gives each distinct position the number of its first appearance. -0 and +0 are one position. Binary is
// recognised by its size, 84 + 50·n bytes for the n facets its header
// declares, before the "solid" test, because many binary writers begin the
// 80-byte header with "solid" too.
#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <limits>
#include <type_traits>

#include "readers.h"

namespace sherd::readers {
namespace {

constexpr std::size_t header_bytes = 84;
constexpr std::size_t facet_bytes = 50;

/// Little-endian uint32 at p.
std::uint32_t load_u32(const char* p) {
  std::uint32_t bits;
  std::memcpy(&bits, p, sizeof bits);
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
  return bits;
}

/// Merges corners at the same position into one vertex of `positions`
/// numbered by first appearance (open addressing with linear probing over
/// vertex numbers). Position is Vec3 (binary) or Eigen::Vector3d (ascii).
template <class Position>
class Welder {
 public:
  Welder(std::vector<Position>& positions, std::size_t expected_vertices) : positions_(positions) {
    rehash(std::bit_ceil(std::max<std::size_t>(2 * expected_vertices, 64)));
  }

  /// The vertex at `position`, created when it is new.
  std::uint32_t add(Position position) {
    for (int axis = 0; axis < 3; ++axis) position[axis] += 0;  // -0 becomes +0
    std::size_t slot = hash(position) & mask_;
    for (;; slot = (slot + 1) & mask_) {
      const std::uint32_t vertex = slots_[slot];
      if (vertex == empty) break;
      if (std::memcmp(positions_[vertex].data(), position.data(), sizeof(Position)) == 0) return vertex;
    }
    const auto vertex = static_cast<std::uint32_t>(positions_.size());
    slots_[slot] = vertex;
    push_back_large(positions_, position);
    if (2 * positions_.size() > slots_.size()) rehash(2 * slots_.size());
    return vertex;
  }

 private:
  static constexpr std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  using Bits = std::conditional_t<sizeof(Position) == 3 * sizeof(float), std::uint32_t, std::uint64_t>;

  static std::size_t hash(const Position& position) {
    std::uint64_t h = 0;
    for (int axis = 0; axis < 3; ++axis) {
      Bits bits;
      std::memcpy(&bits, &position[axis], sizeof bits);
      h = (h ^ bits) * 0x9E3779B97F4A7C15ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h ^ (h >> 32));
  }

  void rehash(std::size_t capacity) {
    slots_.clear();
    reserve_large(slots_, capacity);
    slots_.assign(capacity, empty);
    mask_ = capacity - 1;
    for (std::size_t v = 0; v < positions_.size(); ++v) {
      std::size_t slot = hash(positions_[v]) & mask_;
      while (slots_[slot] != empty) slot = (slot + 1) & mask_;
      slots_[slot] = static_cast<std::uint32_t>(v);
    }
  }

  std::vector<Position>& positions_;
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

/// The welded vertex of a corner of facet `facet`.
template <class Position>
std::uint32_t weld(Welder<Position>& welder, const Position& position, std::size_t facet,
                   const std::filesystem::path& name) {
  if (!position.allFinite())
    throw InvalidInput(name, fmt::format("facet {} has a non-finite coordinate", facet));
  return welder.add(position);
}

ParsedMesh parse_binary(std::string_view bytes, const std::filesystem::path& name) {
  if (bytes.size() < header_bytes)
    throw InvalidInput(name, fmt::format("truncated: a binary STL needs {} header bytes, the file has {}",
                                         header_bytes, bytes.size()));
  const std::uint32_t facets = load_u32(bytes.data() + 80);
  const std::size_t room = (bytes.size() - header_bytes) / facet_bytes;
  if (facets > room)
    throw InvalidInput(name, fmt::format("truncated: header promises {}, file ends after {}",
                                         counted(facets, "facet", "facets"), room));
  ParsedMesh mesh;
  mesh.format = "stl-binary";
  reserve_large(mesh.triangles, facets);
  // A closed scan has about half as many vertices as facets, an open one
  // more by half its boundary.
  reserve_large(mesh.positions, facets / 4 * 3 + 3);
  Welder<Vec3> welder(mesh.positions, facets / 2 + 3);
  const char* record = bytes.data() + header_bytes;
  for (std::size_t f = 0; f < facets; ++f, record += facet_bytes) {
    Triangle triangle;
    for (std::size_t corner = 0; corner < 3; ++corner) {
      // The facet normal (12 bytes) comes first, then three corners.
      std::uint32_t bits[3];
      for (std::size_t axis = 0; axis < 3; ++axis)
        bits[axis] = load_u32(record + 12 * (corner + 1) + 4 * axis);
      const Vec3 position(std::bit_cast<float>(bits[0]), std::bit_cast<float>(bits[1]),
                          std::bit_cast<float>(bits[2]));
      triangle[corner] = weld(welder, position, f, name);
    }
    mesh.add_triangle(triangle);
  }
  mesh.file_vertices = 3 * mesh.faces;
  mesh.welded_vertices = mesh.file_vertices - mesh.positions.size();
  return mesh;
}

ParsedMesh parse_ascii(std::string_view bytes, const std::filesystem::path& name) {
  ParsedMesh mesh;
  mesh.format = "stl-ascii";
  // An ascii facet takes about 250 bytes.
  Welder<Eigen::Vector3d> welder(mesh.double_positions, bytes.size() / 500);
  const char* const begin = bytes.data();
  const char* const end = begin + bytes.size();
  const auto misplaced = [&](const char* p, std::string_view problem) {
    return InvalidInput(name, fmt::format("line {}: {}", line_number(begin, p), problem));
  };
  bool in_facet = false;
  std::size_t corners = 0;
  for (const char* p = skip_spaces(begin, end); p != end; p = skip_spaces(p, end)) {
    const char* stop = token_end(p, end);
    const std::string_view word(p, static_cast<std::size_t>(stop - p));
    if (word == "solid" || word == "endsolid") {
      // The solid's name runs to the end of the line.
      const void* eol = std::memchr(stop, '\n', static_cast<std::size_t>(end - stop));
      p = eol != nullptr ? static_cast<const char*>(eol) : end;
      continue;
    }
    p = stop;
    if (word == "facet") {
      if (in_facet) throw misplaced(stop, "facet inside a facet");
      in_facet = true;
    } else if (word == "endfacet") {
      if (!in_facet) throw misplaced(stop, "endfacet outside a facet");
      in_facet = false;
      mesh.end_face(name);
    } else if (word == "normal" || word == "vertex") {
      Eigen::Vector3d xyz;
      for (int axis = 0; axis < 3; ++axis) {
        p = skip_spaces(p, end);
        double value = 0;
        const char* after = parse_field(p, end, value);
        if (after == nullptr)
          throw_malformed(name, begin, p, end, word == "vertex" ? "vertex" : "facet normal");
        xyz[axis] = value;
        p = after;
      }
      if (word == "vertex") {
        if (!in_facet) throw misplaced(stop, "vertex outside a facet");
        mesh.add_corner(weld(welder, xyz, mesh.faces, name));
        ++corners;
      }
    } else if (word != "outer" && word != "loop" && word != "endloop") {
      throw misplaced(stop, fmt::format("unexpected {}", quote_token(stop - word.size(), end)));
    }
  }
  if (in_facet) throw InvalidInput(name, fmt::format("truncated: facet {} has no endfacet", mesh.faces));
  mesh.file_vertices = corners;
  mesh.welded_vertices = corners - mesh.double_positions.size();
  return mesh;
}

}  // namespace

bool has_binary_stl_size(std::string_view bytes) {
  return bytes.size() >= header_bytes &&
         bytes.size() == header_bytes + facet_bytes * std::size_t{load_u32(bytes.data() + 80)};
}

bool starts_with_solid(std::string_view bytes) {
  const char* const end = bytes.data() + bytes.size();
  const char* p = skip_spaces(bytes.data(), end);
  return std::string_view(p, static_cast<std::size_t>(token_end(p, end) - p)) == "solid";
}

ParsedMesh parse_stl(std::string_view bytes, const std::filesystem::path& name) {
  if (has_binary_stl_size(bytes) || !starts_with_solid(bytes)) return parse_binary(bytes, name);
  return parse_ascii(bytes, name);
}

}  // namespace sherd::readers
