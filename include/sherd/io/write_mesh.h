// Writers for sherd's outputs. Every file is written to a temporary name in
// the target folder and renamed when complete, so a reader never sees a
// partial file and a failure leaves nothing behind.
#pragma once

#include "sherd/mesh.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace sherd {

/// Writes `path` atomically: `fill` streams the content into a temporary file
/// beside it, which is renamed over `path` only when fill returns normally.
/// \throw IoError when the file cannot be created, written or renamed.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& fill);

/// One per-vertex property of a PLY file, typed as it is stored.
struct PlyVertexProperty {
  std::string name;
  std::variant<std::span<const std::int32_t>, std::span<const float>, std::span<const std::uint8_t>> values;
};

/// Writes a binary little-endian PLY with vertices `float x, y, z` at
/// mesh.origin + mesh.positions, or `double x, y, z` at `double_positions`
/// when given (one per vertex: LoadedMesh::input_positions), then the given
/// properties in order, and the triangles as `list uchar int`.
void write_ply(const std::filesystem::path& path, const Mesh& mesh,
               std::span<const PlyVertexProperty> properties,
               std::span<const Eigen::Vector3d> double_positions = {});

/// Polylines over the mesh vertices, written as OBJ `v` and `l` records; the
/// vertices are where write_ply puts them, printed in the shortest form that
/// reads back as the same float or double.
void write_obj_polylines(const std::filesystem::path& path, const Mesh& mesh,
                         std::span<const std::vector<std::uint32_t>> polylines,
                         std::span<const Eigen::Vector3d> double_positions = {});

}  // namespace sherd
