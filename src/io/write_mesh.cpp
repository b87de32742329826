#include "sherd/io/write_mesh.h"

#include "sherd/errors.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <bit>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>
#include <unistd.h>

namespace sherd {
namespace {

static_assert(std::endian::native == std::endian::little, "the PLY writer assumes a little-endian host");

/// A temporary name beside `path` that no concurrent writer will pick.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() /
         fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
}

/// Vertex v as written in float: origin + relative position, rounded once.
Vec3 absolute(const Mesh& mesh, std::size_t v) {
  return (mesh.origin + mesh.positions[v].cast<double>()).cast<float>();
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& fill) {
  const auto temporary = temporary_beside(path);
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(path, "cannot create file: " + std::string(std::strerror(errno)));
      fill(out);
      out.flush();
      if (!out) throw IoError(path, "write failed: " + std::string(std::strerror(errno)));
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) throw IoError(path, "cannot rename temporary file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void write_ply(const std::filesystem::path& path, const Mesh& mesh,
               std::span<const PlyVertexProperty> properties, std::span<const Eigen::Vector3d> double_positions) {
  const std::size_t n = mesh.vertex_count();
  const bool as_double = !double_positions.empty();
  if (as_double && double_positions.size() != n)
    throw Error(fmt::format("{}: {} double positions for {} vertices", path.string(), double_positions.size(), n));
  for (const auto& property : properties) {
    std::visit([&](auto values) {
      if (values.size() != n)
        throw Error(fmt::format("{}: property {} has {} values for {} vertices", path.string(),
                                property.name, values.size(), n));
    }, property.values);
  }
  write_file_atomically(path, [&](std::ostream& out) {
    const std::size_t position_bytes = as_double ? sizeof(Eigen::Vector3d) : sizeof(Vec3);
    std::string header = fmt::format(
        "ply\nformat binary_little_endian 1.0\ncomment written by sherd\n"
        "element vertex {}\nproperty {type} x\nproperty {type} y\nproperty {type} z\n", n,
        fmt::arg("type", as_double ? "double" : "float"));
    std::size_t stride = position_bytes;
    for (const auto& property : properties) {
      std::visit([&](auto values) {
        using T = typename decltype(values)::element_type;
        const char* type = std::is_same_v<T, const float>          ? "float"
                           : std::is_same_v<T, const std::int32_t> ? "int"
                                                                   : "uchar";
        header += fmt::format("property {} {}\n", type, property.name);
        stride += sizeof(T);
      }, property.values);
    }
    header += fmt::format("element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                          mesh.triangle_count());
    out << header;

    // Interleaved into one buffer per block of vertices, one write call per
    // block; a block is encoded in parallel, a column at a time (positions,
    // then each property at its offset in the record), so the property's
    // type is looked up once per piece rather than once per value.
    constexpr std::size_t block = 1 << 18, piece = 1 << 13;
    constexpr std::size_t face_bytes = 1 + 3 * sizeof(std::int32_t);
    std::vector<char> buffer(std::min(block, std::max(n, mesh.triangle_count())) *
                             std::max(stride, face_bytes));
    const auto encode_in_pieces = [&](std::size_t first, std::size_t count, auto&& encode) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count, piece),
                        [&](const auto& range) { encode(range.begin(), range.end()); });
    };
    for (std::size_t first = 0; first < n; first += block) {
      const std::size_t count = std::min(block, n - first);
      encode_in_pieces(first, count, [&](std::size_t begin, std::size_t end) {
        char* record = buffer.data() + (begin - first) * stride;
        for (std::size_t i = begin; i < end; ++i, record += stride) {
          if (as_double) {
            std::memcpy(record, double_positions[i].data(), position_bytes);
          } else {
            const Vec3 p = absolute(mesh, i);
            std::memcpy(record, p.data(), position_bytes);
          }
        }
        std::size_t offset = position_bytes;
        for (const auto& property : properties) {
          std::visit(
              [&](auto values) {
                char* cursor = buffer.data() + (begin - first) * stride + offset;
                for (std::size_t i = begin; i < end; ++i, cursor += stride)
                  std::memcpy(cursor, &values[i], sizeof values[i]);
                offset += sizeof values[0];
              },
              property.values);
        }
      });
      out.write(buffer.data(), static_cast<std::streamsize>(count * stride));
    }
    for (std::size_t first = 0; first < mesh.triangle_count(); first += block) {
      const std::size_t count = std::min(block, mesh.triangle_count() - first);
      encode_in_pieces(first, count, [&](std::size_t begin, std::size_t end) {
        char* cursor = buffer.data() + (begin - first) * face_bytes;
        for (std::size_t t = begin; t < end; ++t) {
          *cursor++ = 3;
          std::memcpy(cursor, mesh.triangles[t].data(), 3 * sizeof(std::uint32_t));
          cursor += 3 * sizeof(std::uint32_t);
        }
      });
      out.write(buffer.data(), static_cast<std::streamsize>(count * face_bytes));
    }
  });
}

void write_obj_polylines(const std::filesystem::path& path, const Mesh& mesh,
                         std::span<const std::vector<std::uint32_t>> polylines,
                         std::span<const Eigen::Vector3d> double_positions) {
  // Only the vertices the lines use are written, renumbered in order of first
  // use, so the file opens as lines rather than as the whole point cloud.
  std::vector<std::uint32_t> obj_index(mesh.vertex_count(), 0);
  std::vector<std::uint32_t> used;
  for (const auto& line : polylines)
    for (std::uint32_t v : line)
      if (obj_index[v] == 0) {
        used.push_back(v);
        obj_index[v] = static_cast<std::uint32_t>(used.size());
      }
  write_file_atomically(path, [&](std::ostream& out) {
    fmt::memory_buffer text;
    fmt::format_to(std::back_inserter(text), "# sherd edge feature lines: {} polylines\n", polylines.size());
    const auto print = [&](const auto& p) { fmt::format_to(std::back_inserter(text), "v {} {} {}\n", p.x(), p.y(), p.z()); };
    for (std::uint32_t v : used) {
      if (double_positions.empty())
        print(absolute(mesh, v));
      else
        print(double_positions[v]);
    }
    for (const auto& line : polylines) {
      text.push_back('l');
      for (std::uint32_t v : line) fmt::format_to(std::back_inserter(text), " {}", obj_index[v]);
      text.push_back('\n');
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

}  // namespace sherd
