// Reading a mesh: the whole file in one read, the format chosen by content
// first and extension second, then the cleaning of stage 0 (docs/method.md)
// shared by all formats (whose parsers have already fan-triangulated the
// polygons) and by meshes from memory (clean_mesh): every
// coordinate is checked and the positions are re-centred when the mesh is
// far from 0, polygons whose fan folds are triangulated again by ear
// clipping, every index is checked, triangles with a repeated corner or an
// exactly zero cross product are dropped and counted, unreferenced vertices
// are counted, and vertex order is kept.
// Every problem is one InvalidInput or IoError line naming the file (README,
// "Segmenting your scans"); face and vertex numbers in messages count from 0, in file
// order.
#include "sherd/io/read_mesh.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "readers.h"

namespace sherd {

namespace readers {

std::string counted(std::uint64_t count, std::string_view singular, std::string_view plural) {
  return fmt::format("{} {}", count, count == 1 ? singular : plural);
}

std::size_t line_number(const char* begin, const char* p) {
  return 1 + static_cast<std::size_t>(std::count(begin, p, '\n'));
}

std::string quote_token(const char* p, const char* end) {
  constexpr std::size_t shown = 40;
  const char* stop = token_end(p, end);
  std::string token(p, std::min<std::size_t>(static_cast<std::size_t>(stop - p), shown));
  for (char& c : token)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return "'" + token + (static_cast<std::size_t>(stop - p) > shown ? "...'" : "'");
}

void ParsedMesh::end_face(const std::filesystem::path& name) {
  if (fan_corners_ < 3)
    throw InvalidInput(name, fmt::format("face {} has {} corner{}, fewer than 3", faces, fan_corners_,
                                         fan_corners_ == 1 ? "" : "s"));
  if (fan_corners_ > 3) polygons_.push_back({faces, triangles.size() - (fan_corners_ - 2), triangles.size()});
  ++faces;
  fan_corners_ = 0;
}

std::size_t ParsedMesh::face_of(std::size_t triangle) const {
  // Triangles before the first polygon, and between polygons, are one face each.
  const auto after =
      std::upper_bound(polygons_.begin(), polygons_.end(), triangle,
                       [](std::size_t t, const Polygon& polygon) { return t < polygon.first; });
  if (after == polygons_.begin()) return triangle;
  const Polygon& polygon = *(after - 1);
  return triangle < polygon.end ? polygon.face : polygon.face + 1 + (triangle - polygon.end);
}

void prefer_huge_pages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void throw_malformed(const std::filesystem::path& name, const char* begin, const char* p, const char* end,
                     std::string_view what) {
  throw InvalidInput(name, fmt::format("line {}: malformed {} {}", line_number(begin, p), what,
                                       p == end || is_space(*p) ? "(missing)" : quote_token(p, end)));
}

}  // namespace readers

namespace {

enum class Format { ply, obj, off, stl };

/// The file's bytes; the buffer is not zero-filled before the read.
struct FileBytes {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
};

/// Closes a file descriptor when it goes out of scope.
struct Descriptor {
  int fd;
  explicit Descriptor(int descriptor) : fd(descriptor) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { ::close(fd); }
};

FileBytes read_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  const Descriptor closer(fd);
  struct stat status {};
  if (::fstat(fd, &status) != 0) throw IoError(path, std::string("cannot read: ") + std::strerror(errno));
  // A regular file is read in one call; a pipe grows the buffer as it comes.
  std::size_t capacity = std::max<std::size_t>(
      S_ISREG(status.st_mode) ? static_cast<std::size_t>(status.st_size) + 1 : 0, 1 << 16);
  FileBytes file{std::make_unique_for_overwrite<char[]>(capacity), 0};
  readers::prefer_huge_pages(file.data.get(), capacity);
  for (;;) {
    if (file.size == capacity) {
      auto bigger = std::make_unique_for_overwrite<char[]>(2 * capacity);
      readers::prefer_huge_pages(bigger.get(), 2 * capacity);
      std::memcpy(bigger.get(), file.data.get(), file.size);
      file.data = std::move(bigger);
      capacity *= 2;
    }
    const ::ssize_t got = ::read(fd, file.data.get() + file.size, capacity - file.size);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw IoError(path, std::string("cannot read: ") + std::strerror(errno));
    if (got == 0) return file;
    file.size += static_cast<std::size_t>(got);
  }
}

std::string lower_extension(const std::filesystem::path& name) {
  std::string extension = name.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

/// Whether the first word of the text, past '#' comment lines, ends in OFF.
bool starts_with_off(std::string_view bytes) {
  const char* p = bytes.data();
  const char* const end = p + bytes.size();
  for (p = readers::skip_spaces(p, end); p != end && *p == '#'; p = readers::skip_spaces(p, end)) {
    const void* eol = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    p = eol != nullptr ? static_cast<const char*>(eol) : end;
  }
  const std::string_view word(p, static_cast<std::size_t>(readers::token_end(p, end) - p));
  return word.ends_with("OFF") && word.size() <= 8;
}

/// Whether a line among the first 64 KiB starts with the OBJ record "v ".
bool has_obj_vertex_line(std::string_view bytes) {
  const std::string_view head = bytes.substr(0, 1 << 16);
  for (std::size_t at = 0; at < head.size();) {
    const std::string_view line = head.substr(at);
    if (line.starts_with("v ") || line.starts_with("v\t")) return true;
    const std::size_t eol = head.find('\n', at);
    if (eol == std::string_view::npos) break;
    at = eol + 1;
  }
  return false;
}

Format detect_format(std::string_view bytes, const std::filesystem::path& name) {
  if (bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n")) return Format::ply;
  if (starts_with_off(bytes)) return Format::off;
  if (readers::has_binary_stl_size(bytes) || readers::starts_with_solid(bytes)) return Format::stl;
  const std::string extension = lower_extension(name);
  if (extension == ".obj" || has_obj_vertex_line(bytes)) return Format::obj;
  if (extension == ".ply") return Format::ply;
  if (extension == ".off") return Format::off;
  if (extension == ".stl") return Format::stl;
  throw InvalidInput(name, "unknown mesh format (expected .ply, .obj, .off or .stl)");
}

/// The origin the analysis measures one axis from, for coordinates spanning
/// [low, high] on it: 0 when the span lies within two of its widths of 0
/// (float then resolves the mesh to 10^-7 of its width already), else the
/// span's centre rounded to a multiple of the largest float spacing among
/// the coordinates. Then, for a float coordinate x, x − origin is a multiple
/// of x's spacing smaller than |x|, so a float itself: origin + (x − origin)
/// gives x back exactly, and the outputs write float input unchanged.
double origin_of(double low, double high) {
  const double width = high - low, centre = low / 2 + high / 2;
  const double largest = std::max(std::abs(low), std::abs(high));
  if (largest == 0) return 0;
  const double spacing = std::max(std::ldexp(1.0, std::ilogb(largest) - 23), std::ldexp(1.0, -149));
  if (std::abs(centre) < 2 * width + 2 * spacing) return 0;
  return std::round(centre / spacing) * spacing;
}

/// "face F uses vertex C, but there are only N vertices", for any integer C.
template <class Corner>
InvalidInput corner_error(const std::filesystem::path& name, std::size_t face, Corner corner,
                          std::size_t vertices) {
  return InvalidInput(name, fmt::format("face {} uses vertex {}, but there {} only {} vert{}", face, corner,
                                        vertices == 1 ? "is" : "are", vertices,
                                        vertices == 1 ? "ex" : "ices"));
}

/// Stage 0 for the vertices of `raw` (see the top of the file): the count
/// and every coordinate checked, the origin chosen and the positions made
/// relative to it, into `loaded`.
void place_vertices(RawMesh& raw, LoadedMesh& loaded, const std::filesystem::path& name) {
  const std::size_t n = raw.vertex_count();
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput(name, fmt::format("{} vertices, more than 32-bit indices can address", n));
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), high = -low;
  const auto check_and_bound = [&](const auto& file_positions) {
    for (std::size_t v = 0; v < file_positions.size(); ++v) {
      if (!file_positions[v].allFinite())
        throw InvalidInput(name, fmt::format("vertex {} has a non-finite coordinate", v));
      low = low.cwiseMin(file_positions[v].template cast<double>());
      high = high.cwiseMax(file_positions[v].template cast<double>());
    }
  };
  check_and_bound(raw.positions);
  check_and_bound(raw.double_positions);
  Mesh& mesh = loaded.mesh;
  if (n > 0)
    for (int axis = 0; axis < 3; ++axis) mesh.origin[axis] = origin_of(low[axis], high[axis]);
  const auto relative = [&](const Eigen::Vector3d& p) { return Vec3((p - mesh.origin).cast<float>()); };
  if (raw.double_positions.empty()) {
    mesh.positions = std::move(raw.positions);
    if (mesh.origin != Eigen::Vector3d::Zero())
      for (Vec3& p : mesh.positions) p = relative(p.cast<double>());
  } else {
    readers::reserve_large(mesh.positions, n);
    for (std::size_t v = 0; v < n; ++v) {
      mesh.positions.push_back(relative(raw.double_positions[v]));
      if (!mesh.positions.back().allFinite())
        throw InvalidInput(name, fmt::format("vertex {} has a coordinate beyond float range", v));
    }
    loaded.input_positions = std::move(raw.double_positions);
  }
}

/// Stage 0 for the triangles, once the vertices are placed: every corner
/// checked, triangles with a repeated corner or an exactly zero cross
/// product dropped and counted, unreferenced vertices counted, into
/// `loaded`. `face_of(t)` is the number of the face triangle t comes from.
template <class FaceOf>
void keep_usable_triangles(std::vector<Triangle>&& triangles, const FaceOf& face_of, LoadedMesh& loaded,
                           const std::filesystem::path& name) {
  CleaningReport& report = loaded.cleaning;
  const std::vector<Vec3>& positions = loaded.mesh.positions;
  const std::size_t n = positions.size();
  // Each triangle judged in parallel: the area test reads its corners'
  // positions, at random in a shuffled file (on a 3.94M-vertex scan most
  // of reading went there). Then, in file order on one thread, the first
  // bad corner is reported, the dropped counted and the rest kept. Both
  // passes ask for the corners' memory 16 triangles ahead
  // (__builtin_prefetch), so that the cache misses overlap instead of
  // coming one after another.
  constexpr std::size_t ahead = 16;
  enum Verdict : std::uint8_t { keep, bad_corner, repeated_corner, zero_area };
  const auto verdict = std::make_unique_for_overwrite<Verdict[]>(triangles.size());  // every entry written
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 16384), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      if (i + ahead < range.end())
        for (const std::uint32_t c : triangles[i + ahead])
          if (c < n) __builtin_prefetch(positions.data() + c);
      const Triangle t = triangles[i];
      verdict[i] = t[0] >= n || t[1] >= n || t[2] >= n               ? bad_corner
                   : t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ? repeated_corner
                   : (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]) == Vec3::Zero()
                       ? zero_area
                       : keep;
    }
  });
  std::vector<std::uint8_t> used(n, 0);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (i + ahead < triangles.size())
      for (const std::uint32_t c : triangles[i + ahead])
        if (c < n) __builtin_prefetch(used.data() + c, 1);
    const Triangle t = triangles[i];
    switch (verdict[i]) {
      case bad_corner:
        for (const std::uint32_t corner : t)
          if (corner >= n) throw corner_out_of_range(name, face_of(i), std::uint64_t{corner}, n);
        break;
      case repeated_corner:
        ++report.dropped_repeated_corner;
        break;
      case zero_area:
        ++report.dropped_zero_area;
        break;
      case keep:
        triangles[kept++] = t;
        used[t[0]] = used[t[1]] = used[t[2]] = 1;
        break;
    }
  }
  triangles.resize(kept);
  if (triangles.empty()) {
    const std::size_t dropped = report.dropped_repeated_corner + report.dropped_zero_area;
    throw InvalidInput(name, dropped == 0 ? std::string("no triangles")
                                          : fmt::format("no triangles ({} dropped as degenerate)", dropped));
  }
  report.unreferenced_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  loaded.mesh.triangles = std::move(triangles);
}

/// Stage 0 cleaning of a parsed file: clean_mesh's two steps, with the
/// polygons whose fan folds triangulated again between them and faces
/// numbered as the file numbers them.
LoadedMesh clean(readers::ParsedMesh parsed, const std::filesystem::path& name) {
  LoadedMesh loaded;
  CleaningReport& report = loaded.cleaning;
  report.format = std::move(parsed.format);
  report.file_vertices = parsed.file_vertices;
  report.file_faces = parsed.faces;
  report.welded_vertices = parsed.welded_vertices;
  place_vertices(parsed, loaded, name);
  parsed.triangulate_polygons(loaded.mesh.positions);
  keep_usable_triangles(std::move(parsed.triangles), [&](std::size_t t) { return parsed.face_of(t); }, loaded,
                        name);
  loaded.vertex_properties = std::move(parsed.vertex_properties);
  return loaded;
}

}  // namespace

LoadedMesh read_mesh(const std::filesystem::path& path) {
  const FileBytes file = read_file(path);
  return read_mesh_from_memory(std::string_view(file.data.get(), file.size), path);
}

LoadedMesh read_mesh_from_memory(std::string_view bytes, const std::filesystem::path& name) {
  if (bytes.empty()) throw InvalidInput(name, "empty file");
  switch (detect_format(bytes, name)) {
    case Format::ply:
      return clean(readers::parse_ply(bytes, name), name);
    case Format::obj:
      return clean(readers::parse_obj(bytes, name), name);
    case Format::off:
      return clean(readers::parse_off(bytes, name), name);
    case Format::stl:
      return clean(readers::parse_stl(bytes, name), name);
  }
  throw InvalidInput(name, "unknown mesh format (expected .ply, .obj, .off or .stl)");
}

LoadedMesh clean_mesh(RawMesh raw, const std::filesystem::path& name,
                      const std::filesystem::path& triangles_name) {
  LoadedMesh loaded;
  loaded.cleaning.file_vertices = raw.vertex_count();
  loaded.cleaning.file_faces = raw.triangles.size();
  place_vertices(raw, loaded, name);
  keep_usable_triangles(std::move(raw.triangles), [](std::size_t t) { return t; }, loaded,
                        triangles_name.empty() ? name : triangles_name);
  return loaded;
}

InvalidInput corner_out_of_range(const std::filesystem::path& name, std::size_t face, std::int64_t corner,
                                 std::size_t vertices) {
  return corner_error(name, face, corner, vertices);
}

InvalidInput corner_out_of_range(const std::filesystem::path& name, std::size_t face, std::uint64_t corner,
                                 std::size_t vertices) {
  return corner_error(name, face, corner, vertices);
}

const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> extensions{".ply", ".obj", ".off", ".stl"};
  return extensions;
}

}  // namespace sherd
