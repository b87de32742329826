// PLY reader (Turk's format as written by scanners, MeshLab and sherd itself):
// ascii, binary_little_endian and binary_big_endian, every scalar type under
// its old and its sized name, x/y/z anywhere in the vertex record, the face
// list under vertex_indices or vertex_index with any count and index type.
// Other elements (edge, material, ...) are skipped in every encoding, lists
// included. Scalar vertex properties other than x, y, z come back by name as
// doubles: that is how labelled files (gt_facet, gt_fracture) and sherd's own
// output (segment, fracture, edge, roughness) are read. Coordinates come back
// as float when the file stores them as float (or narrower), as double when
// it stores double, int or uint, and always as double from ascii.
//
// Speed: binary vertices stored as exactly `float x, y, z` are one memcpy,
// other fixed-size records one memcpy per value at precomputed offsets, and
// faces stored as `list uchar int|uint` (nearly every writer) take a loop
// without type dispatch. Counts from the
// header are never trusted for allocation: reservations are bounded by what
// the remaining bytes can hold, so a lying header costs nothing but an error.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>

#include "readers.h"

namespace sherd::readers {
namespace {

enum class Encoding { ascii, binary_little_endian, binary_big_endian };

enum class Type : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

/// Bytes of a value of the type in the binary encodings.
constexpr std::size_t size_of(Type type) {
  constexpr std::array<std::size_t, 8> sizes{1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<std::size_t>(type)];
}

/// The type a PLY header names, under either of its two spellings.
std::optional<Type> type_named(std::string_view word) {
  static constexpr std::array<std::pair<std::string_view, Type>, 16> names{{
      {"char", Type::i8},
      {"int8", Type::i8},
      {"uchar", Type::u8},
      {"uint8", Type::u8},
      {"short", Type::i16},
      {"int16", Type::i16},
      {"ushort", Type::u16},
      {"uint16", Type::u16},
      {"int", Type::i32},
      {"int32", Type::i32},
      {"uint", Type::u32},
      {"uint32", Type::u32},
      {"float", Type::f32},
      {"float32", Type::f32},
      {"double", Type::f64},
      {"float64", Type::f64},
  }};
  for (const auto& [spelling, type] : names)
    if (spelling == word) return type;
  return std::nullopt;
}

/// One `property` line of the header.
struct Property {
  std::string name;
  Type type = Type::f32;  ///< the value type; for a list, the item type
  bool list = false;
  Type count_type = Type::u8;
};

/// One `element` line of the header with its properties.
struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

/// What the header declares.
struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  ///< first byte after the end_header line
};

/// The element's count with the noun a message uses for its records.
std::string records_of(const Element& element) {
  if (element.name == "vertex") return counted(element.count, "vertex", "vertices");
  if (element.name == "face") return counted(element.count, "face", "faces");
  return counted(element.count, fmt::format("'{}' element", element.name),
                 fmt::format("'{}' elements", element.name));
}

/// Splits a header line into its blank-separated words.
std::vector<std::string_view> words_of(const char* p, const char* end) {
  std::vector<std::string_view> words;
  for (p = skip_blanks(p, end); p != end; p = skip_blanks(p, end)) {
    const char* stop = token_end(p, end);
    words.emplace_back(p, static_cast<std::size_t>(stop - p));
    p = stop;
  }
  return words;
}

/// Reads and checks the header, from the 'ply' line to end_header.
Header parse_header(std::string_view bytes, const std::filesystem::path& name) {
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n"))
    throw InvalidInput(name, "not a PLY file (it does not start with a 'ply' line)");
  Header header;
  bool has_format = false;
  const char* const end = bytes.data() + bytes.size();
  const char* p = bytes.data() + bytes.find('\n') + 1;
  for (std::size_t line = 2;; ++line) {
    if (p == end) throw InvalidInput(name, "PLY header has no end_header line");
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (eol == nullptr) eol = end;
    const auto words = words_of(p, eol);
    p = eol == end ? end : eol + 1;
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    const auto malformed = [&] {
      return InvalidInput(name, fmt::format("PLY header line {}: malformed '{}' line", line, words[0]));
    };
    if (words[0] == "end_header") {
      if (words.size() != 1) throw malformed();
      break;
    }
    if (words[0] == "format") {
      if (words.size() != 3) throw malformed();
      if (words[1] == "ascii")
        header.encoding = Encoding::ascii;
      else if (words[1] == "binary_little_endian")
        header.encoding = Encoding::binary_little_endian;
      else if (words[1] == "binary_big_endian")
        header.encoding = Encoding::binary_big_endian;
      else
        throw InvalidInput(name, fmt::format("PLY header line {}: unknown format '{}'", line, words[1]));
      has_format = true;
    } else if (words[0] == "element") {
      Element element;
      if (words.size() != 3) throw malformed();
      const char* count_end = words[2].data() + words[2].size();
      if (parse_number(words[2].data(), count_end, element.count) != count_end)
        throw InvalidInput(name,
                           fmt::format("PLY header line {}: malformed element count '{}'", line, words[2]));
      element.name = words[1];
      header.elements.push_back(std::move(element));
    } else if (words[0] == "property") {
      if (header.elements.empty())
        throw InvalidInput(name, fmt::format("PLY header line {}: property before any element", line));
      Property property;
      property.list = words.size() > 1 && words[1] == "list";
      if (words.size() != (property.list ? 5u : 3u)) throw malformed();
      const std::string_view type_word = words[property.list ? 3 : 1];
      const std::string_view count_word = property.list ? words[2] : "uchar";
      const auto type = type_named(type_word);
      const auto count_type = type_named(count_word);
      if (!type || !count_type)
        throw InvalidInput(name, fmt::format("PLY header line {}: unknown property type '{}'", line,
                                             type ? count_word : type_word));
      property.type = *type;
      property.count_type = *count_type;
      property.name = words.back();
      auto& properties = header.elements.back().properties;
      if (std::any_of(properties.begin(), properties.end(),
                      [&](const Property& other) { return other.name == property.name; }))
        throw InvalidInput(name, fmt::format("PLY header line {}: element '{}' has two properties named '{}'",
                                             line, header.elements.back().name, property.name));
      properties.push_back(std::move(property));
    } else {
      throw InvalidInput(name, fmt::format("PLY header line {}: unexpected '{}'", line, words[0]));
    }
  }
  if (!has_format) throw InvalidInput(name, "PLY header has no format line");
  header.data_offset = static_cast<std::size_t>(p - bytes.data());
  return header;
}

/// What a vertex property becomes: a coordinate, an extra property, or
/// nothing (vertex lists are skipped).
struct VertexRole {
  int coordinate = -1;                   ///< 0, 1, 2 for x, y, z
  std::vector<double>* extra = nullptr;  ///< where an extra scalar goes
};

/// Checks the vertex element and maps each of its properties to its role,
/// creating the extra property arrays in `mesh`.
std::vector<VertexRole> vertex_roles(const Element& vertex, ParsedMesh& mesh,
                                     const std::filesystem::path& name) {
  std::vector<VertexRole> roles(vertex.properties.size());
  std::array<bool, 3> found{};
  for (std::size_t i = 0; i < roles.size(); ++i) {
    const Property& property = vertex.properties[i];
    const auto axis = std::string_view("xyz").find(property.name);
    if (property.name.size() == 1 && axis != std::string_view::npos) {
      if (property.list)
        throw InvalidInput(name, fmt::format("PLY vertex property '{}' is a list", property.name));
      roles[i].coordinate = static_cast<int>(axis);
      found[axis] = true;
    } else if (!property.list) {
      roles[i].extra = &mesh.vertex_properties[property.name];
    }
  }
  for (std::size_t axis = 0; axis < 3; ++axis)
    if (!found[axis])
      throw InvalidInput(name, fmt::format("PLY vertex element has no '{}' property", "xyz"[axis]));
  return roles;
}

/// The index of the face element's corner list.
std::size_t corner_list_of(const Element& face, const std::filesystem::path& name) {
  for (std::size_t i = 0; i < face.properties.size(); ++i) {
    const Property& property = face.properties[i];
    if (property.list && (property.name == "vertex_indices" || property.name == "vertex_index")) return i;
  }
  throw InvalidInput(name, "PLY element face has no vertex_indices list");
}

/// A corner index as read (any type), or nullopt when it is not a valid
/// 32-bit vertex index (negative, fractional, NaN, too large).
std::optional<std::uint32_t> as_index(double value) {
  if (!(value >= 0 && value <= std::numeric_limits<std::uint32_t>::max()) || value != std::floor(value))
    return std::nullopt;
  return static_cast<std::uint32_t>(value);
}

/// Throws "face F has invalid vertex index X".
[[noreturn]] void throw_bad_index(const std::filesystem::path& name, std::size_t face, double value) {
  throw InvalidInput(name, fmt::format("face {} has invalid vertex index {}", face, value));
}

/// Throws "truncated: header promises N faces, file ends after M".
[[noreturn]] void throw_truncated(const std::filesystem::path& name, const Element& element,
                                  std::size_t read) {
  throw InvalidInput(
      name, fmt::format("truncated: header promises {}, file ends after {}", records_of(element), read));
}

/// Reads the binary records of one element from `p`, advancing it.
class BinaryReader {
 public:
  BinaryReader(const char* p, const char* end, bool swap, const std::filesystem::path& name)
      : p_(p), end_(end), swap_(swap), name_(name) {}

  /// Reads the vertex element into positions and extra properties.
  void vertices(const Element& vertex, const std::vector<VertexRole>& roles, ParsedMesh& mesh);
  /// Reads the face element; property `corner_list` holds the corners.
  void faces(const Element& face, std::size_t corner_list, ParsedMesh& mesh);
  /// Moves past an element sherd does not use.
  void skip(const Element& element);

 private:
  /// The value of type T stored at `at` in the file's byte order.
  template <class T>
  T load(const char* at) const {
    char bytes[sizeof(T)];
    std::memcpy(bytes, at, sizeof bytes);
    if (swap_) std::reverse(bytes, bytes + sizeof bytes);
    T value;
    std::memcpy(&value, bytes, sizeof value);
    return value;
  }

  /// The value of a property of type `type` stored at `at`, as a double.
  double value(Type type, const char* at) const {
    switch (type) {
      case Type::i8:
        return load<std::int8_t>(at);
      case Type::u8:
        return load<std::uint8_t>(at);
      case Type::i16:
        return load<std::int16_t>(at);
      case Type::u16:
        return load<std::uint16_t>(at);
      case Type::i32:
        return load<std::int32_t>(at);
      case Type::u32:
        return load<std::uint32_t>(at);
      case Type::f32:
        return load<float>(at);
      case Type::f64:
        return load<double>(at);
    }
    return 0;
  }

  /// Bytes from p_ to the end of the file.
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  /// Bytes of one record when it has no lists, else 0.
  static std::size_t fixed_size(const Element& element);
  /// The fewest bytes a record can take (lists empty), at least 1.
  static std::size_t min_size(const Element& element);

  /// Walks record `index` of `element` at p_, calling on_scalar(property,
  /// bytes) and on_list(property, count, bytes), and advances p_ past it.
  template <class OnScalar, class OnList>
  void record(const Element& element, std::size_t index, OnScalar&& on_scalar, OnList&& on_list);

  const char* p_;
  const char* end_;
  bool swap_;
  const std::filesystem::path& name_;
};

std::size_t BinaryReader::fixed_size(const Element& element) {
  std::size_t size = 0;
  for (const Property& property : element.properties) {
    if (property.list) return 0;
    size += size_of(property.type);
  }
  return size;
}

std::size_t BinaryReader::min_size(const Element& element) {
  std::size_t size = 0;
  for (const Property& property : element.properties)
    size += size_of(property.list ? property.count_type : property.type);
  return std::max<std::size_t>(size, 1);
}

template <class OnScalar, class OnList>
void BinaryReader::record(const Element& element, std::size_t index, OnScalar&& on_scalar, OnList&& on_list) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    const Property& property = element.properties[i];
    const std::size_t size = size_of(property.list ? property.count_type : property.type);
    if (remaining() < size) throw_truncated(name_, element, index);
    if (!property.list) {
      on_scalar(i, p_);
      p_ += size;
      continue;
    }
    const double count = value(property.count_type, p_);
    p_ += size;
    const std::size_t item = size_of(property.type);
    if (!(count >= 0) || count != std::floor(count))
      throw InvalidInput(name_, fmt::format("{} {}: invalid list length {}", element.name, index, count));
    if (count > static_cast<double>(remaining() / item)) throw_truncated(name_, element, index);
    const auto items = static_cast<std::size_t>(count);
    on_list(i, items, p_);
    p_ += items * item;
  }
}

void BinaryReader::vertices(const Element& vertex, const std::vector<VertexRole>& roles, ParsedMesh& mesh) {
  const std::size_t record_size = fixed_size(vertex);
  // Coordinates typed double, int or uint are kept as double, others as float.
  bool wide = false;
  for (std::size_t i = 0; i < roles.size(); ++i) {
    const Type type = vertex.properties[i].type;
    wide |= roles[i].coordinate >= 0 && (type == Type::f64 || type == Type::i32 || type == Type::u32);
  }
  if (record_size == 0) {
    // Vertex records with lists: walk each one.
    const std::size_t bound = std::min<std::size_t>(vertex.count, remaining() / min_size(vertex));
    if (wide)
      reserve_large(mesh.double_positions, bound);
    else
      reserve_large(mesh.positions, bound);
    for (std::size_t v = 0; v < vertex.count; ++v) {
      Eigen::Vector3d position = Eigen::Vector3d::Zero();
      record(
          vertex, v,
          [&](std::size_t i, const char* at) {
            const double x = value(vertex.properties[i].type, at);
            if (roles[i].coordinate >= 0)
              position[roles[i].coordinate] = x;
            else
              push_back_large(*roles[i].extra, x);
          },
          [](std::size_t, std::size_t, const char*) {});
      if (wide)
        push_back_large(mesh.double_positions, position);
      else
        push_back_large(mesh.positions, Vec3(position.cast<float>()));
    }
    return;
  }
  if (vertex.count > remaining() / record_size) throw_truncated(name_, vertex, remaining() / record_size);
  const auto n = static_cast<std::size_t>(vertex.count);
  std::array<std::size_t, 3> axis_offset{};
  std::array<Type, 3> axis_type{};
  std::vector<std::pair<std::size_t, Type>> extra_layout;
  std::vector<double*> extra_values;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < roles.size(); ++i) {
    const Type type = vertex.properties[i].type;
    if (roles[i].coordinate >= 0) {
      axis_offset[roles[i].coordinate] = offset;
      axis_type[roles[i].coordinate] = type;
    } else {
      reserve_large(*roles[i].extra, n);
      roles[i].extra->resize(n);
      extra_layout.emplace_back(offset, type);
      extra_values.push_back(roles[i].extra->data());
    }
    offset += size_of(type);
  }
  if (wide) {
    reserve_large(mesh.double_positions, n);
    mesh.double_positions.resize(n);
  } else {
    reserve_large(mesh.positions, n);
    mesh.positions.resize(n);
  }
  const bool all_float =
      std::all_of(axis_type.begin(), axis_type.end(), [](Type t) { return t == Type::f32; });
  if (all_float && !swap_ && record_size == sizeof(Vec3) &&
      axis_offset == std::array<std::size_t, 3>{0, 4, 8}) {
    // Exactly `float x, y, z` in the host's byte order: the records are the array.
    static_assert(sizeof(Vec3) == 3 * sizeof(float));
    // n may be 0 (the data pointer then null, which memcpy must not see).
    if (n) std::memcpy(static_cast<void*>(mesh.positions.data()), p_, n * sizeof(Vec3));
    p_ += n * record_size;
    return;
  }
  for (std::size_t v = 0; v < n; ++v) {
    const char* at = p_ + v * record_size;
    if (wide) {
      for (int axis = 0; axis < 3; ++axis)
        mesh.double_positions[v][axis] = value(axis_type[axis], at + axis_offset[axis]);
    } else if (Vec3& position = mesh.positions[v]; all_float) {
      for (int axis = 0; axis < 3; ++axis) position[axis] = load<float>(at + axis_offset[axis]);
    } else {
      for (int axis = 0; axis < 3; ++axis)
        position[axis] = static_cast<float>(value(axis_type[axis], at + axis_offset[axis]));
    }
    for (std::size_t k = 0; k < extra_layout.size(); ++k)
      extra_values[k][v] = value(extra_layout[k].second, at + extra_layout[k].first);
  }
  p_ += n * record_size;
}

void BinaryReader::faces(const Element& face, std::size_t corner_list, ParsedMesh& mesh) {
  const Property& list = face.properties[corner_list];
  reserve_large(mesh.triangles, std::min<std::size_t>(face.count, remaining() / min_size(face)));
  const bool common_layout = face.properties.size() == 1 && list.count_type == Type::u8 &&
                             (list.type == Type::i32 || list.type == Type::u32);
  if (common_layout) {
    // `list uchar int|uint vertex_indices` and nothing else.
    const bool is_signed = list.type == Type::i32;
    const auto check = [&](std::uint32_t index, std::size_t f) {
      if (is_signed && static_cast<std::int32_t>(index) < 0)
        throw_bad_index(name_, f, static_cast<std::int32_t>(index));
      return index;
    };
    for (std::size_t f = 0; f < face.count; ++f) {
      if (p_ == end_) throw_truncated(name_, face, f);
      const auto count = static_cast<std::uint8_t>(*p_++);
      if (remaining() < 4u * count) throw_truncated(name_, face, f);
      if (count == 3) {
        mesh.add_triangle({check(load<std::uint32_t>(p_), f), check(load<std::uint32_t>(p_ + 4), f),
                           check(load<std::uint32_t>(p_ + 8), f)});
        p_ += 12;
        continue;
      }
      for (std::size_t c = 0; c < count; ++c, p_ += 4) mesh.add_corner(check(load<std::uint32_t>(p_), f));
      mesh.end_face(name_);
    }
    return;
  }
  for (std::size_t f = 0; f < face.count; ++f) {
    record(
        face, f, [](std::size_t, const char*) {},
        [&](std::size_t i, std::size_t count, const char* at) {
          if (i != corner_list) return;
          for (std::size_t c = 0; c < count; ++c) {
            const double x = value(list.type, at + c * size_of(list.type));
            const auto index = as_index(x);
            if (!index) throw_bad_index(name_, f, x);
            mesh.add_corner(*index);
          }
        });
    mesh.end_face(name_);
  }
}

void BinaryReader::skip(const Element& element) {
  if (element.properties.empty()) return;
  if (const std::size_t record_size = fixed_size(element); record_size != 0) {
    if (element.count > remaining() / record_size) throw_truncated(name_, element, remaining() / record_size);
    p_ += static_cast<std::size_t>(element.count) * record_size;
    return;
  }
  for (std::size_t r = 0; r < element.count; ++r)
    record(
        element, r, [](std::size_t, const char*) {}, [](std::size_t, std::size_t, const char*) {});
}

/// Reads whitespace-separated records of the ascii encoding.
class AsciiReader {
 public:
  AsciiReader(std::string_view bytes, std::size_t offset, const std::filesystem::path& name)
      : begin_(bytes.data()), p_(bytes.data() + offset), end_(bytes.data() + bytes.size()), name_(name) {}

  /// Reads the vertex element into positions and extra properties.
  void vertices(const Element& vertex, const std::vector<VertexRole>& roles, ParsedMesh& mesh);
  /// Reads the face element; property `corner_list` holds the corners.
  void faces(const Element& face, std::size_t corner_list, ParsedMesh& mesh);
  /// Moves past an element sherd does not use.
  void skip(const Element& element);

 private:
  /// Bytes from p_ to the end of the file.
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  /// Moves to the next token of record `index`; the file ending there means
  /// the header promised more records than there are.
  void next(const Element& element, std::size_t index) {
    p_ = skip_spaces(p_, end_);
    if (p_ == end_) throw_truncated(name_, element, index);
  }

  /// The number of type T at p_, which must end at a separator; `what`
  /// names it in the message when it is malformed.
  template <class T>
  T number(std::string_view what) {
    T value{};
    const char* after = parse_field(p_, end_, value);
    if (after == nullptr) throw_malformed(name_, begin_, p_, end_, what);
    p_ = after;
    return value;
  }

  /// A list length or an index: a non-negative integer.
  std::uint64_t count(std::string_view what) { return number<std::uint64_t>(what); }

  /// Moves past the token at p_.
  void skip_token() { p_ = token_end(p_, end_); }

  const char* begin_;
  const char* p_;
  const char* end_;
  const std::filesystem::path& name_;
};

void AsciiReader::vertices(const Element& vertex, const std::vector<VertexRole>& roles, ParsedMesh& mesh) {
  // Every value takes at least one character and one separator.
  const std::size_t bound = remaining() / (2 * vertex.properties.size()) + 1;
  const auto reserve = std::min<std::size_t>(vertex.count, bound);
  reserve_large(mesh.double_positions, reserve);
  for (const VertexRole& role : roles)
    if (role.extra != nullptr) reserve_large(*role.extra, reserve);
  for (std::size_t v = 0; v < vertex.count; ++v) {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < roles.size(); ++i) {
      next(vertex, v);
      if (roles[i].coordinate >= 0) {
        position[roles[i].coordinate] = number<double>("vertex coordinate");
      } else if (roles[i].extra != nullptr) {
        push_back_large(*roles[i].extra, number<double>("vertex property"));
      } else {
        for (std::uint64_t items = count("list length"); items > 0; --items) {
          next(vertex, v);
          skip_token();
        }
      }
    }
    push_back_large(mesh.double_positions, position);
  }
}

void AsciiReader::faces(const Element& face, std::size_t corner_list, ParsedMesh& mesh) {
  // A face takes at least eight characters, "3 0 1 2\n".
  reserve_large(mesh.triangles, std::min<std::size_t>(face.count, remaining() / 8 + 1));
  for (std::size_t f = 0; f < face.count; ++f) {
    for (std::size_t i = 0; i < face.properties.size(); ++i) {
      next(face, f);
      if (!face.properties[i].list) {
        skip_token();
        continue;
      }
      for (std::uint64_t items = count("list length"); items > 0; --items) {
        next(face, f);
        if (i != corner_list) {
          skip_token();
          continue;
        }
        std::int64_t index = 0;
        const char* after = parse_field(p_, end_, index);
        if (after == nullptr) throw_malformed(name_, begin_, p_, end_, "vertex index");
        if (index < 0 || index > std::numeric_limits<std::uint32_t>::max())
          throw_bad_index(name_, f, static_cast<double>(index));
        mesh.add_corner(static_cast<std::uint32_t>(index));
        p_ = after;
      }
    }
    mesh.end_face(name_);
  }
}

void AsciiReader::skip(const Element& element) {
  if (element.properties.empty()) return;
  for (std::size_t r = 0; r < element.count; ++r) {
    for (const Property& property : element.properties) {
      next(element, r);
      if (!property.list) {
        skip_token();
        continue;
      }
      for (std::uint64_t items = count("list length"); items > 0; --items) {
        next(element, r);
        skip_token();
      }
    }
  }
}

/// Reads the data of every element in header order with Reader.
template <class Reader>
void read_elements(const Header& header, Reader& reader, ParsedMesh& mesh,
                   const std::filesystem::path& name) {
  bool seen_vertex = false;
  bool seen_face = false;
  for (const Element& element : header.elements) {
    if (element.name == "vertex") {
      if (std::exchange(seen_vertex, true)) throw InvalidInput(name, "PLY header has two vertex elements");
      if (element.count > std::numeric_limits<std::uint32_t>::max())
        throw InvalidInput(
            name,
            fmt::format("header promises {} vertices, more than 32-bit indices can address", element.count));
      reader.vertices(element, vertex_roles(element, mesh, name), mesh);
      mesh.file_vertices = mesh.vertex_count();
    } else if (element.name == "face") {
      if (std::exchange(seen_face, true)) throw InvalidInput(name, "PLY header has two face elements");
      reader.faces(element, corner_list_of(element, name), mesh);
    } else {
      reader.skip(element);
    }
  }
  if (!seen_vertex) throw InvalidInput(name, "PLY header has no vertex element");
}

}  // namespace

ParsedMesh parse_ply(std::string_view bytes, const std::filesystem::path& name) {
  const Header header = parse_header(bytes, name);
  ParsedMesh mesh;
  if (header.encoding == Encoding::ascii) {
    mesh.format = "ply-ascii";
    AsciiReader reader(bytes, header.data_offset, name);
    read_elements(header, reader, mesh, name);
  } else {
    const bool big = header.encoding == Encoding::binary_big_endian;
    mesh.format = big ? "ply-binary-be" : "ply-binary-le";
    BinaryReader reader(bytes.data() + header.data_offset, bytes.data() + bytes.size(),
                        big != (std::endian::native == std::endian::big), name);
    read_elements(header, reader, mesh, name);
  }
  return mesh;
}

}  // namespace sherd::readers
