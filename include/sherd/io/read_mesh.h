// Mesh readers: PLY (ascii, binary little/big endian), OBJ, OFF, STL (ascii
// and binary), chosen by content first and extension second. Stage 0 of
// docs/method.md: positions are re-centred for the analysis when the mesh is far from
// 0, polygons are triangulated (fanned when convex, ear-clipped when not),
// STL corners are welded by exact position, triangles with a repeated corner or zero area are dropped and
// counted. Vertex order of the file is kept: mesh vertex i is file vertex i.
#pragma once

#include "sherd/errors.h"
#include "sherd/mesh.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sherd {

/// What loading found and removed, for the JSON report.
struct CleaningReport {
  std::string format;                      ///< "ply-ascii", "ply-binary-le", "obj", "stl-binary", ...
  std::size_t file_vertices = 0;           ///< vertices as stored (STL: 3 per facet, before welding)
  std::size_t file_faces = 0;              ///< polygons as stored
  std::size_t welded_vertices = 0;         ///< STL corners merged into an earlier one
  std::size_t dropped_repeated_corner = 0; ///< triangles with two equal indices
  std::size_t dropped_zero_area = 0;       ///< triangles whose corners are collinear
  std::size_t unreferenced_vertices = 0;   ///< vertices no triangle uses
};

/// A loaded mesh with what cleaning did and, for PLY, every other scalar
/// vertex property by name (gt_facet, gt_fracture, segment, ...).
///
/// `mesh.positions` are float, relative to `mesh.origin`: 0 for a mesh within
/// two of its widths of 0 along an axis, otherwise the centre of its box
/// (rounded so that float input comes back exactly, see read_mesh.cpp).
/// What the file stores is kept for writing back unchanged: float positions
/// are origin + positions exactly; double ones are kept in `input_positions`.
struct LoadedMesh {
  Mesh mesh;
  /// The file's positions when it stores them as double, else empty. Double
  /// are: the text formats (OBJ, OFF, ascii PLY and STL), whose decimals
  /// parse to the nearest double, and PLY coordinates typed double, int or
  /// uint. sherd's outputs write these positions back as double.
  std::vector<Eigen::Vector3d> input_positions;
  CleaningReport cleaning;
  std::map<std::string, std::vector<double>> vertex_properties;
};

/// Reads a mesh file.
/// \throw IoError when the file is missing or unreadable.
/// \throw InvalidInput when its content is not a usable triangle mesh; the
///        message names the file and the problem in one line.
[[nodiscard]] LoadedMesh read_mesh(const std::filesystem::path& path);

/// Reads a mesh from bytes already in memory; `name` is used in messages and
/// its extension as the format hint. What the fuzzers call.
[[nodiscard]] LoadedMesh read_mesh_from_memory(std::string_view bytes, const std::filesystem::path& name);

/// A mesh before stage 0: positions as a file or a caller stores them, in
/// float or in double (only one of the two filled), and triangles whose
/// corners are not checked yet.
struct RawMesh {
  std::vector<Vec3> positions;
  std::vector<Eigen::Vector3d> double_positions;
  std::vector<Triangle> triangles;

  [[nodiscard]] std::size_t vertex_count() const { return positions.size() + double_positions.size(); }
};

/// Stage 0 on a mesh in memory: the cleaning read_mesh gives every file
/// once it is parsed, in the same code and with the same messages (the
/// Python module's arrays come through here). Every coordinate is checked
/// (finite, and within float range once re-centred), the positions are
/// re-centred when the mesh is far from 0 (LoadedMesh says how; double
/// positions are kept in `input_positions`), every corner is checked,
/// triangles with a repeated corner or zero area are dropped and counted,
/// unreferenced vertices counted. Messages about vertices name `name`,
/// those about triangles `triangles_name` (empty: `name`); a face in them
/// is a triangle, counted from 0. The report's format is left empty.
/// \throw InvalidInput as read_mesh does.
[[nodiscard]] LoadedMesh clean_mesh(RawMesh raw, const std::filesystem::path& name,
                                    const std::filesystem::path& triangles_name = {});

/// The error stage 0 gives for face `face` using vertex `corner` of a mesh
/// of `vertices` vertices: what clean_mesh throws, for a caller that meets
/// such a corner before it fits a Triangle (a negative or 64-bit index).
[[nodiscard]] InvalidInput corner_out_of_range(const std::filesystem::path& name, std::size_t face,
                                               std::int64_t corner, std::size_t vertices);
[[nodiscard]] InvalidInput corner_out_of_range(const std::filesystem::path& name, std::size_t face,
                                               std::uint64_t corner, std::size_t vertices);

/// File extensions read_mesh understands, lower case with the dot.
[[nodiscard]] const std::vector<std::string>& mesh_extensions();

}  // namespace sherd
