// The mesh readers on small files written by the tests: every format and
// encoding reads a unit square, a fan-triangulated quad or a cube exactly;
// PLY extra vertex properties come back by name; STL corners are welded;
// cleaning counts what it drops; and every kind of bad input
// gives its typed error, one line naming the file and the problem.
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_mesh.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sherd/errors.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;

/// Appends `value` to `out` in little- or big-endian byte order.
template <class T>
void put(std::string& out, T value, bool big_endian = false) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof value);
  if (big_endian) std::reverse(bytes, bytes + sizeof value);
  out.append(bytes, sizeof value);
}

/// The unit cube: vertex x + 2y + 4z at (x, y, z), six outward quads.
const std::vector<Vec3> cube_positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                       {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
const std::vector<std::array<std::uint32_t, 4>> cube_quads{{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

/// The cube as twelve triangles, each quad fanned from its first corner.
std::vector<Triangle> cube_triangles() {
  std::vector<Triangle> triangles;
  for (const auto& q : cube_quads) {
    triangles.push_back({q[0], q[1], q[2]});
    triangles.push_back({q[0], q[2], q[3]});
  }
  return triangles;
}

/// A binary STL of the cube's twelve triangles, the header starting "solid"
/// as many writers do.
std::string binary_stl_cube() {
  std::string bytes = "solid binary cube";
  bytes.resize(80, ' ');
  const auto triangles = cube_triangles();
  put(bytes, static_cast<std::uint32_t>(triangles.size()));
  for (const Triangle& t : triangles) {
    for (int i = 0; i < 3; ++i) put(bytes, 0.0f);  // normal, ignored
    for (std::uint32_t v : t)
      for (int axis = 0; axis < 3; ++axis) put(bytes, cube_positions[v][axis]);
    put(bytes, std::uint16_t{0});
  }
  return bytes;
}

/// Checks that `loaded` is the cube with its fan-triangulated quads.
void expect_cube(const LoadedMesh& loaded) {
  ASSERT_EQ(loaded.mesh.positions.size(), 8u);
  for (std::size_t v = 0; v < 8; ++v)
    EXPECT_EQ(loaded.mesh.positions[v], cube_positions[v]) << "vertex " << v;
  EXPECT_EQ(loaded.mesh.triangles, cube_triangles());
  EXPECT_EQ(loaded.cleaning.unreferenced_vertices, 0u);
}

class ReadMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sherd_read_mesh_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Writes `bytes` to `name` in the test's folder.
  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  /// Expects read_mesh(path) to throw exactly E with a one-line message that
  /// names the file and contains `problem`.
  template <class E>
  static void expect_error(const fs::path& path, const std::string& problem) {
    try {
      (void)read_mesh(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const E& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      EXPECT_NE(message.find(problem), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong error type: " << e.what();
    }
  }

  fs::path dir_;
};

constexpr const char* ascii_square =
    "ply\nformat ascii 1.0\ncomment unit square\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST_F(ReadMesh, PlyAsciiUnitSquare) {
  const LoadedMesh loaded = read_mesh(write("square.ply", ascii_square));
  EXPECT_EQ(loaded.cleaning.format, "ply-ascii");
  ASSERT_EQ(loaded.mesh.positions.size(), 4u);
  EXPECT_EQ(loaded.mesh.positions[2], Vec3(1, 1, 0));
  EXPECT_EQ(loaded.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(loaded.cleaning.file_vertices, 4u);
  EXPECT_EQ(loaded.cleaning.file_faces, 2u);
  EXPECT_TRUE(loaded.vertex_properties.empty());
}

TEST_F(ReadMesh, PlyBinaryLittleEndianQuadIsFanTriangulated) {
  std::string bytes =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 4\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\r\n";
  for (const Vec3& p : std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}})
    for (int axis = 0; axis < 3; ++axis) put(bytes, p[axis]);
  put(bytes, std::uint8_t{4});
  for (std::int32_t v : {0, 1, 2, 3}) put(bytes, v);
  const LoadedMesh loaded = read_mesh(write("quad.ply", bytes));
  EXPECT_EQ(loaded.cleaning.format, "ply-binary-le");
  EXPECT_EQ(loaded.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(loaded.cleaning.file_faces, 1u);
}

TEST_F(ReadMesh, PlyBinaryBigEndianCommonLayout) {
  // float x, y, z and `list uchar int`, the layout of the fast paths, with
  // the bytes swapped.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : cube_positions)
    for (int axis = 0; axis < 3; ++axis) put(bytes, p[axis], true);
  for (const auto& q : cube_quads) {
    put(bytes, std::uint8_t{4});
    for (std::uint32_t v : q) put(bytes, static_cast<std::int32_t>(v), true);
  }
  const LoadedMesh loaded = read_mesh(write("cube_be.ply", bytes));
  EXPECT_EQ(loaded.cleaning.format, "ply-binary-be");
  expect_cube(loaded);
}

TEST_F(ReadMesh, PlyBinaryBigEndianCubeWithOtherTypes) {
  // x as double, z before y, face counts as ushort and indices as uint,
  // under the sized type names and the vertex_index spelling.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 8\nproperty float64 x\n"
      "property float32 z\nproperty int16 y\nelement face 6\n"
      "property list uint16 uint32 vertex_index\nend_header\n";
  for (const Vec3& p : cube_positions) {
    put(bytes, static_cast<double>(p.x()), true);
    put(bytes, p.z(), true);
    put(bytes, static_cast<std::int16_t>(p.y()), true);
  }
  for (const auto& q : cube_quads) {
    put(bytes, std::uint16_t{4}, true);
    for (std::uint32_t v : q) put(bytes, v, true);
  }
  const LoadedMesh loaded = read_mesh(write("cube.ply", bytes));
  EXPECT_EQ(loaded.cleaning.format, "ply-binary-be");
  expect_cube(loaded);
  EXPECT_EQ(loaded.cleaning.file_faces, 6u);
}

/// The cube as PLY in `encoding`, with elements and properties around the
/// ones the reader needs: a material element before the vertices, a colour
/// before x, a face property and a texture list around the corner list, and
/// an edge element with a list after the faces.
std::string decorated_cube(const std::string& encoding) {
  std::string bytes = "ply\nformat " + encoding +
                      " 1.0\nelement material 2\nproperty uchar shininess\nproperty list uchar float rgb\n"
                      "element vertex 8\nproperty uchar red\nproperty float x\nproperty float y\n"
                      "property float z\nproperty int gt_facet\nproperty list uchar int neighbours\n"
                      "element face 6\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
                      "property list uchar float texcoord\nelement edge 2\nproperty list int int pair\n"
                      "property short crease\nend_header\n";
  if (encoding == "ascii") {
    bytes += "7 3 0.1 0.2 0.3\n9 0\n";
    for (std::size_t v = 0; v < 8; ++v) {
      const Vec3& p = cube_positions[v];
      bytes += "200 " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) +
               " " + std::to_string(10 + v) + " 2 1 2\n";
    }
    for (const auto& q : cube_quads)
      bytes += "5 4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
               std::to_string(q[3]) + " 2 0.5 0.5\n";
    bytes += "2 0 1 -3\n2 2 3 4\n";
    return bytes;
  }
  const bool big = encoding == "binary_big_endian";
  put(bytes, std::uint8_t{7});
  put(bytes, std::uint8_t{3});
  for (float c : {0.1f, 0.2f, 0.3f}) put(bytes, c, big);
  put(bytes, std::uint8_t{9});
  put(bytes, std::uint8_t{0});
  for (std::size_t v = 0; v < 8; ++v) {
    put(bytes, std::uint8_t{200});
    for (int axis = 0; axis < 3; ++axis) put(bytes, cube_positions[v][axis], big);
    put(bytes, static_cast<std::int32_t>(10 + v), big);
    put(bytes, std::uint8_t{2});
    put(bytes, std::int32_t{1}, big);
    put(bytes, std::int32_t{2}, big);
  }
  for (const auto& q : cube_quads) {
    put(bytes, std::uint8_t{5});
    put(bytes, std::uint8_t{4});
    for (std::uint32_t v : q) put(bytes, static_cast<std::int32_t>(v), big);
    put(bytes, std::uint8_t{2});
    put(bytes, 0.5f, big);
    put(bytes, 0.5f, big);
  }
  for (int e = 0; e < 2; ++e) {
    put(bytes, std::int32_t{2}, big);
    put(bytes, std::int32_t{e}, big);
    put(bytes, std::int32_t{e + 1}, big);
    put(bytes, std::int16_t{-3}, big);
  }
  return bytes;
}

TEST_F(ReadMesh, PlySkipsOtherElementsAndPropertiesInEveryEncoding) {
  for (const std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(encoding);
    const LoadedMesh loaded = read_mesh(write("decorated_" + encoding + ".ply", decorated_cube(encoding)));
    expect_cube(loaded);
    ASSERT_EQ(loaded.vertex_properties.size(), 2u);
    EXPECT_EQ(loaded.vertex_properties.at("red"), std::vector<double>(8, 200));
    const std::vector<double> facets{10, 11, 12, 13, 14, 15, 16, 17};
    EXPECT_EQ(loaded.vertex_properties.at("gt_facet"), facets);
  }
}

TEST_F(ReadMesh, PlyExtraVertexPropertiesByName) {
  // sherd's own output layout: float x y z, int segment, uchar fracture,
  // uchar edge, float roughness, then a labelled file's gt_* properties.
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty int segment\nproperty uchar fracture\nproperty uchar edge\n"
      "property float roughness\nproperty int gt_facet\nproperty uint8 gt_fracture\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const std::vector<Vec3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (std::size_t v = 0; v < 4; ++v) {
    for (int axis = 0; axis < 3; ++axis) put(bytes, square[v][axis]);
    put(bytes, v == 3 ? std::int32_t{-1} : static_cast<std::int32_t>(v));
    put(bytes, static_cast<std::uint8_t>(v % 2));
    put(bytes, std::uint8_t{1});
    put(bytes, 0.25f * static_cast<float>(v));
    put(bytes, static_cast<std::int32_t>(100 + v));
    put(bytes, std::uint8_t{0});
  }
  for (const Triangle& t : std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}) {
    put(bytes, std::uint8_t{3});
    for (std::uint32_t v : t) put(bytes, static_cast<std::int32_t>(v));
  }
  const LoadedMesh loaded = read_mesh(write("labelled.ply", bytes));
  const auto& p = loaded.vertex_properties;
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p.at("segment"), (std::vector<double>{0, 1, 2, -1}));
  EXPECT_EQ(p.at("fracture"), (std::vector<double>{0, 1, 0, 1}));
  EXPECT_EQ(p.at("edge"), (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(p.at("roughness"), (std::vector<double>{0, 0.25, 0.5, 0.75}));
  EXPECT_EQ(p.at("gt_facet"), (std::vector<double>{100, 101, 102, 103}));
  EXPECT_EQ(p.at("gt_fracture"), (std::vector<double>{0, 0, 0, 0}));
  EXPECT_EQ(loaded.mesh.triangles.size(), 2u);
}

TEST_F(ReadMesh, ObjAllCornerFormsAndIgnoredRecords) {
  const std::string obj =
      "# exported\nmtllib cube.mtl\no square\n"
      "v 0 0 0 1.0\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0\r\nv\t0 1 0\n"
      "vt 0 0\nvn 0 0 1\ng part\ns off\nusemtl stone\n"
      "f 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 4//1\nl 1 2\n";
  const LoadedMesh loaded = read_mesh(write("square.obj", obj));
  EXPECT_EQ(loaded.cleaning.format, "obj");
  ASSERT_EQ(loaded.mesh.positions.size(), 4u);
  EXPECT_EQ(loaded.mesh.positions[3], Vec3(0, 1, 0));
  EXPECT_EQ(loaded.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
}

TEST_F(ReadMesh, ObjNegativeIndicesAndPolygons) {
  // Relative indices count back from the vertices defined so far; the
  // quad of the second part is fan-triangulated.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3/1 -2/2 -1/3\n"
      "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf -4 -3 -2 -1\n";
  const LoadedMesh loaded = read_mesh(write("relative.obj", obj));
  EXPECT_EQ(loaded.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {3, 4, 5}, {3, 5, 6}}));
  EXPECT_EQ(loaded.cleaning.file_faces, 2u);
  EXPECT_EQ(loaded.cleaning.file_vertices, 7u);
}

TEST_F(ReadMesh, OffCubeWithColoursAndComments) {
  std::string off = "# a cube\nCOFF\n8 6 12 # counts\n\n";
  for (const Vec3& p : cube_positions)
    off +=
        std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + " 255 0 0 255\n";
  for (const auto& q : cube_quads)
    off += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "  0.5 0.5 0.5\n";
  const LoadedMesh loaded = read_mesh(write("cube.off", off));
  EXPECT_EQ(loaded.cleaning.format, "off");
  expect_cube(loaded);
  // Counts may also follow the keyword on its line.
  const LoadedMesh triangle = read_mesh(write("triangle.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(triangle.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
}

TEST_F(ReadMesh, StlAsciiCubeIsWelded) {
  std::string stl = "solid cube made by hand\n";
  for (const Triangle& t : cube_triangles()) {
    stl += "  facet normal 0 0 0\n    outer loop\n";
    for (std::uint32_t v : t) {
      const Vec3& p = cube_positions[v];
      stl += "      vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
             std::to_string(p.z()) + "\n";
    }
    stl += "    endloop\n  endfacet\n";
  }
  stl += "endsolid cube made by hand\n";
  const LoadedMesh loaded = read_mesh(write("cube.stl", stl));
  EXPECT_EQ(loaded.cleaning.format, "stl-ascii");
  EXPECT_EQ(loaded.mesh.positions.size(), 8u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 12u);
  EXPECT_EQ(loaded.cleaning.file_vertices, 36u);
  EXPECT_EQ(loaded.cleaning.welded_vertices, 28u);
  EXPECT_EQ(loaded.cleaning.unreferenced_vertices, 0u);
}

TEST_F(ReadMesh, StlBinaryCubeIsWeldedInOrderOfFirstAppearance) {
  const LoadedMesh loaded = read_mesh(write("cube.stl", binary_stl_cube()));
  EXPECT_EQ(loaded.cleaning.format, "stl-binary");
  ASSERT_EQ(loaded.mesh.positions.size(), 8u);
  EXPECT_EQ(loaded.cleaning.file_faces, 12u);
  EXPECT_EQ(loaded.cleaning.welded_vertices, 28u);
  // The first facet is cube triangle {0, 2, 3}: its corners become 0, 1, 2.
  EXPECT_EQ(loaded.mesh.positions[0], cube_positions[0]);
  EXPECT_EQ(loaded.mesh.positions[1], cube_positions[2]);
  EXPECT_EQ(loaded.mesh.positions[2], cube_positions[3]);
  EXPECT_EQ(loaded.mesh.triangles[0], (Triangle{0, 1, 2}));
  // Every triangle keeps its corners' positions.
  const auto expected = cube_triangles();
  for (std::size_t t = 0; t < 12; ++t)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(loaded.mesh.positions[loaded.mesh.triangles[t][c]], cube_positions[expected[t][c]]);
}

TEST_F(ReadMesh, StlWeldsMinusZeroWithZero) {
  std::string stl = "solid s\n";
  for (const char* z : {"0", "-0"})
    stl += std::string("facet normal 0 0 1\nouter loop\nvertex 0 0 ") + z +
           "\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  const LoadedMesh loaded = read_mesh(write("zeros.stl", stl));
  EXPECT_EQ(loaded.mesh.positions.size(), 3u);
}

/// Twice the area vector of triangle t of `mesh`.
Eigen::Vector3d doubled_area(const Mesh& mesh, const Triangle& t) {
  const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
  return (mesh.positions[t[1]].cast<double>() - a).cross(mesh.positions[t[2]].cast<double>() - a);
}

TEST_F(ReadMesh, ConcavePolygonsAreTriangulatedInTheirPlane) {
  // A star of ten points (radii 1 and 0.4, 20 corners) in the plane through
  // the origin whose normal is (0, 0.6, 0.8), and an arrowhead (reflex
  // corner 1, where the fan from corner 0 folds) in the plane z = 0. Their
  // true areas: 20 · ½ · 1 · 0.4 · sin(18°) for the star (twenty triangles
  // around its centre), 1.5 for the arrowhead (shoelace formula).
  const Eigen::Vector3d u(1, 0, 0), v(0, 0.8, -0.6), normal = u.cross(v);
  std::string obj;
  for (int i = 0; i < 20; ++i) {
    const double angle = 2 * std::numbers::pi * i / 20, radius = i % 2 == 0 ? 1.0 : 0.4;
    const Eigen::Vector3d p = radius * (std::cos(angle) * u + std::sin(angle) * v);
    obj += fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
  }
  obj += "v -1 -1 0\nv 0 -0.5 0\nv 1 -1 0\nv 0 1 0\nf";  // vertices 21-24 (1-based)
  for (int i = 1; i <= 20; ++i) obj += fmt::format(" {}", i);
  obj += "\nf 21 22 23 24\n";
  const LoadedMesh loaded = read_mesh(write("polygons.obj", obj));
  ASSERT_EQ(loaded.mesh.triangles.size(), 18u + 2u);
  EXPECT_EQ(loaded.cleaning.file_faces, 2u);
  double star = 0, arrowhead = 0;
  for (std::size_t t = 0; t < loaded.mesh.triangles.size(); ++t) {
    const Eigen::Vector3d area = doubled_area(loaded.mesh, loaded.mesh.triangles[t]) / 2;
    const Eigen::Vector3d plane_normal = t < 18 ? normal : Eigen::Vector3d(0, 0, 1);
    EXPECT_GT(area.dot(plane_normal), 0) << "triangle " << t << " is folded over";
    (t < 18 ? star : arrowhead) += area.norm();
  }
  EXPECT_NEAR(star, 20 * 0.5 * 0.4 * std::sin(std::numbers::pi / 10), 1e-5);
  EXPECT_NEAR(arrowhead, 1.5, 1e-6);
}

TEST_F(ReadMesh, DegenerateTrianglesAreCountedAndDropped) {
  // Vertices 0-3 a square, 4 on the line through 0 and 1, 5 unused. Faces:
  // a good triangle, one with a repeated corner, one of zero area, and a quad
  // whose fan gives one good and one repeated-corner triangle.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 5 5 5\n"
      "f 1 2 3\nf 1 1 2\nf 1 2 5\nf 1 3 4 1\n";
  const LoadedMesh loaded = read_mesh(write("degenerate.obj", obj));
  EXPECT_EQ(loaded.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(loaded.cleaning.dropped_repeated_corner, 2u);
  EXPECT_EQ(loaded.cleaning.dropped_zero_area, 1u);
  EXPECT_EQ(loaded.cleaning.unreferenced_vertices, 2u);  // 4 and 5
  EXPECT_EQ(loaded.cleaning.file_faces, 4u);
  EXPECT_EQ(loaded.mesh.positions.size(), 6u);  // vertex order and count kept
}

TEST_F(ReadMesh, FormatIsDetectedByContentBeforeExtension) {
  EXPECT_EQ(read_mesh(write("square.dat", ascii_square)).cleaning.format, "ply-ascii");
  EXPECT_EQ(read_mesh(write("really_ply.obj", ascii_square)).cleaning.format, "ply-ascii");
  EXPECT_EQ(read_mesh(write("noext", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).cleaning.format, "obj");
  EXPECT_EQ(read_mesh(write("cube.bin", binary_stl_cube())).cleaning.format, "stl-binary");
  EXPECT_EQ(read_mesh(write("tri.txt", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")).cleaning.format, "off");
}

/// A 10 × 10 grid of jittered points over 1 m² at `offset`, two triangles
/// per cell, its positions exactly as doubles.
std::pair<Mesh, std::vector<Eigen::Vector3d>> jittered_grid(const Eigen::Vector3d& offset) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  Mesh mesh;
  std::vector<Eigen::Vector3d> exact;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      exact.push_back(offset + Eigen::Vector3d(x / 9.0 + jitter(random), y / 9.0 + jitter(random), jitter(random)));
      mesh.positions.push_back(Vec3::Zero());
    }
  for (std::uint32_t y = 0; y < 9; ++y)
    for (std::uint32_t x = 0; x < 9; ++x) {
      const std::uint32_t v = 10 * y + x;
      mesh.triangles.push_back({v, v + 1, v + 11});
      mesh.triangles.push_back({v, v + 11, v + 10});
    }
  return {mesh, exact};
}

/// Where vertex v of a loaded mesh is, in double.
Eigen::Vector3d absolute(const Mesh& mesh, std::size_t v) { return mesh.origin + mesh.positions[v].cast<double>(); }

TEST_F(ReadMesh, FarFromTheOriginDoublePositionsAreKeptAndWrittenBackExactly) {
  // Georeferenced: 10^6 m out, where float resolves only 6 cm.
  const auto [grid, exact] = jittered_grid({1e6 + 0.123, 2e6 + 0.456, 1e5 + 0.789});
  write_ply(dir_ / "double.ply", grid, {}, exact);
  const LoadedMesh loaded = read_mesh(dir_ / "double.ply");
  EXPECT_EQ(loaded.input_positions, exact);
  for (std::size_t v = 0; v < exact.size(); ++v)
    EXPECT_LT((absolute(loaded.mesh, v) - exact[v]).norm(), 1e-6) << "vertex " << v;
  write_ply(dir_ / "again.ply", loaded.mesh, {}, loaded.input_positions);
  std::ifstream again(dir_ / "again.ply", std::ios::binary);
  const std::string header(std::istreambuf_iterator<char>(again), {});
  EXPECT_NE(header.find("property double x\nproperty double y\nproperty double z\n"), std::string::npos);
  EXPECT_EQ(read_mesh(dir_ / "again.ply").input_positions, exact);

  // Text is read as double: every digit a double holds survives.
  std::string obj;
  for (const Eigen::Vector3d& p : exact) obj += fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
  obj += "f 1 2 12\n";
  EXPECT_EQ(read_mesh(write("far.obj", obj)).input_positions, exact);
}

TEST_F(ReadMesh, LargePlyWithPropertiesComesBackAsWritten) {
  // More vertices and triangles than one block of the writer (2^18 of
  // each, encoded in parallel): every record must land in its place.
  constexpr std::uint32_t nx = 640, ny = 450;
  Mesh grid;
  for (std::uint32_t j = 0; j <= ny; ++j)
    for (std::uint32_t i = 0; i <= nx; ++i)
      grid.positions.emplace_back(float(i), float(j), 0.001f * float(i * j % 97));
  const auto at = [&](std::uint32_t i, std::uint32_t j) { return j * (nx + 1) + i; };
  for (std::uint32_t j = 0; j < ny; ++j)
    for (std::uint32_t i = 0; i < nx; ++i) {
      grid.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      grid.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const std::size_t n = grid.vertex_count();
  std::vector<std::int32_t> id(n);
  std::vector<std::uint8_t> odd(n);
  std::vector<float> half(n);
  for (std::size_t v = 0; v < n; ++v)
    id[v] = static_cast<std::int32_t>(v) - 5, odd[v] = v % 2, half[v] = 0.5f * static_cast<float>(v);
  const std::vector<PlyVertexProperty> properties = {{"id", std::span<const std::int32_t>(id)},
                                                     {"odd", std::span<const std::uint8_t>(odd)},
                                                     {"half", std::span<const float>(half)}};
  write_ply(dir_ / "large.ply", grid, properties);
  const LoadedMesh loaded = read_mesh(dir_ / "large.ply");
  ASSERT_EQ(loaded.mesh.vertex_count(), n);
  ASSERT_EQ(loaded.mesh.triangles, grid.triangles);
  for (std::size_t v = 0; v < n; ++v)
    ASSERT_EQ(absolute(loaded.mesh, v), grid.positions[v].cast<double>()) << v;
  const auto& p = loaded.vertex_properties;
  ASSERT_EQ(p.size(), 3u);
  for (std::size_t v = 0; v < n; ++v) {
    ASSERT_EQ(p.at("id")[v], id[v]) << v;
    ASSERT_EQ(p.at("odd")[v], odd[v]) << v;
    ASSERT_EQ(p.at("half")[v], half[v]) << v;
  }
}

TEST_F(ReadMesh, FarFromTheOriginFloatPositionsComeBackExactly) {
  // Float input is re-centred too, and origin + position is the file's float
  // exactly, so no copy is kept and the output writes it unchanged.
  auto [grid, exact] = jittered_grid({1e5, -3e5, 0.05});
  for (std::size_t v = 0; v < exact.size(); ++v) grid.positions[v] = exact[v].cast<float>();
  write_ply(dir_ / "float.ply", grid, {});
  const LoadedMesh loaded = read_mesh(dir_ / "float.ply");
  EXPECT_TRUE(loaded.input_positions.empty());
  EXPECT_NE(loaded.mesh.origin.x(), 0);
  EXPECT_NE(loaded.mesh.origin.y(), 0);
  EXPECT_EQ(loaded.mesh.origin.z(), 0);  // within two widths of 0: not moved
  for (std::size_t v = 0; v < exact.size(); ++v) {
    EXPECT_LT(loaded.mesh.positions[v].cwiseAbs().maxCoeff(), 2) << "vertex " << v;
    EXPECT_EQ(absolute(loaded.mesh, v), grid.positions[v].cast<double>()) << "vertex " << v;
  }
  write_ply(dir_ / "again.ply", loaded.mesh, {});
  const LoadedMesh again = read_mesh(dir_ / "again.ply");
  for (std::size_t v = 0; v < exact.size(); ++v)
    EXPECT_EQ(absolute(again.mesh, v), grid.positions[v].cast<double>()) << "vertex " << v;
}

/// The problem after "NAME: " in the message of the InvalidInput `call` throws.
template <class Call>
std::string problem_of(Call&& call, const std::string& name) {
  try {
    (void)call();
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << message;
    return message.substr(std::min(message.size(), name.size() + 2));
  }
  ADD_FAILURE() << "no InvalidInput for " << name;
  return "";
}

TEST_F(ReadMesh, CleanMeshRefusesAsTheReadersWithTheirWords) {
  // Arrays in memory (the Python module's) and an OBJ file of the same
  // mesh: the same problem in the same words, vertex problems under the
  // name of the positions, triangle problems under that of the triangles.
  struct Case {
    std::vector<Eigen::Vector3d> positions;
    std::vector<Triangle> triangles;
    bool about_vertices;
  };
  const std::vector<Eigen::Vector3d> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  auto with = [&](std::size_t v, double x) {
    auto p = square;
    p[v].x() = x;
    return p;
  };
  const std::vector<Case> cases{
      {with(2, std::numeric_limits<double>::quiet_NaN()), {{0, 1, 2}}, true},
      {with(1, std::numeric_limits<double>::infinity()), {{0, 1, 2}}, true},
      {with(3, 1e300), {{0, 1, 2}}, true},  // finite in double, beyond float
      {square, {{0, 1, 2}, {0, 2, 9}}, false},
      {square, {{0, 0, 1}, {1, 2, 2}}, false},  // repeated corners only
      {square, {{0, 1, 1}, {0, 1, 3}, {1, 1, 2}}, true},  // one usable: no error
      {{}, {}, false},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    std::string obj;
    for (const Eigen::Vector3d& p : c.positions) obj += fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
    for (const Triangle& t : c.triangles) obj += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    const fs::path file = write(fmt::format("case{}.obj", i), obj.empty() ? "# nothing\n" : obj);
    RawMesh raw{.positions = {}, .double_positions = c.positions, .triangles = c.triangles};
    if (i == 5) {
      const LoadedMesh from_file = read_mesh(file);
      const LoadedMesh from_memory = clean_mesh(raw, "V", "F");
      EXPECT_EQ(from_memory.mesh.triangles, from_file.mesh.triangles);
      EXPECT_EQ(from_memory.cleaning.dropped_repeated_corner, 2u);
      EXPECT_EQ(from_memory.cleaning.unreferenced_vertices, from_file.cleaning.unreferenced_vertices);
      continue;
    }
    const std::string from_file = problem_of([&] { return read_mesh(file); }, file.string());
    const std::string from_memory =
        problem_of([&] { return clean_mesh(raw, "V", "F"); }, c.about_vertices ? "V" : "F");
    EXPECT_FALSE(from_file.empty()) << "case " << i;
    EXPECT_EQ(from_memory, from_file) << "case " << i;
  }
  // A corner that does not fit a Triangle at all, met by the caller.
  EXPECT_EQ(std::string(corner_out_of_range("F", 3, std::int64_t{-1}, 4).what()),
            "F: face 3 uses vertex -1, but there are only 4 vertices");
  EXPECT_EQ(std::string(corner_out_of_range("F", 0, std::uint64_t{1} << 40, 1).what()),
            "F: face 0 uses vertex 1099511627776, but there is only 1 vertex");
}

TEST_F(ReadMesh, CleanMeshRecentresAsTheReaders) {
  // The same far-off grid as a double PLY and as arrays in memory, double
  // and float: the same origin and relative positions as the reader's.
  const auto [grid, exact] = jittered_grid({1e6 + 0.123, 2e6 + 0.456, 1e5 + 0.789});
  write_ply(dir_ / "double.ply", grid, {}, exact);
  const LoadedMesh file = read_mesh(dir_ / "double.ply");
  const LoadedMesh memory =
      clean_mesh({.positions = {}, .double_positions = exact, .triangles = grid.triangles}, "V");
  EXPECT_NE(file.mesh.origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(memory.mesh.origin, file.mesh.origin);
  EXPECT_EQ(memory.mesh.positions, file.mesh.positions);
  EXPECT_EQ(memory.input_positions, exact);
  EXPECT_EQ(memory.cleaning.file_vertices, exact.size());
  EXPECT_EQ(memory.cleaning.file_faces, grid.triangles.size());

  std::vector<Vec3> floats;
  for (const Eigen::Vector3d& p : exact) floats.push_back(p.cast<float>());
  Mesh float_grid = grid;
  float_grid.positions = floats;
  write_ply(dir_ / "float.ply", float_grid, {});
  const LoadedMesh float_file = read_mesh(dir_ / "float.ply");
  const LoadedMesh float_memory =
      clean_mesh({.positions = floats, .double_positions = {}, .triangles = grid.triangles}, "V");
  EXPECT_EQ(float_memory.mesh.origin, float_file.mesh.origin);
  EXPECT_EQ(float_memory.mesh.positions, float_file.mesh.positions);
  EXPECT_TRUE(float_memory.input_positions.empty());
}

TEST_F(ReadMesh, FromMemoryMatchesFile) {
  const LoadedMesh from_memory = read_mesh_from_memory(ascii_square, "square.ply");
  const LoadedMesh from_file = read_mesh(write("square.ply", ascii_square));
  EXPECT_EQ(from_memory.mesh.positions, from_file.mesh.positions);
  EXPECT_EQ(from_memory.mesh.triangles, from_file.mesh.triangles);
  EXPECT_EQ(mesh_extensions(), (std::vector<std::string>{".ply", ".obj", ".off", ".stl"}));
}

TEST_F(ReadMesh, MissingFile) { expect_error<IoError>(dir_ / "absent.ply", "No such file"); }

TEST_F(ReadMesh, FolderIsNotReadable) {
  fs::create_directories(dir_ / "folder.ply");
  expect_error<IoError>(dir_ / "folder.ply", "cannot read");
}

TEST_F(ReadMesh, EmptyFile) { expect_error<InvalidInput>(write("empty.ply", ""), "empty"); }

TEST_F(ReadMesh, UnknownFormat) {
  expect_error<InvalidInput>(write("notes.txt", "hello, this is no mesh\n"), "unknown mesh format");
}

TEST_F(ReadMesh, TruncatedBinaryPly) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  std::string bytes = header;
  for (int i = 0; i < 6; ++i) put(bytes, 0.5f);  // two vertices of four
  expect_error<InvalidInput>(write("short_vertices.ply", bytes),
                             "truncated: header promises 4 vertices, file ends after 2");
  bytes = header;
  for (int i = 0; i < 12; ++i) put(bytes, static_cast<float>(i));
  put(bytes, std::uint8_t{3});
  for (std::int32_t v : {0, 1, 2}) put(bytes, v);
  put(bytes, std::uint8_t{3});
  put(bytes, std::int32_t{0});  // the second face stops after one corner
  expect_error<InvalidInput>(write("short_faces.ply", bytes),
                             "truncated: header promises 2 faces, file ends after 1");
}

TEST_F(ReadMesh, TruncatedBinaryStl) {
  std::string bytes = binary_stl_cube();
  bytes.replace(0, 5, "xxxxx");  // not "solid", so it is binary by content
  bytes.resize(84 + 50 * 5 + 20);
  expect_error<InvalidInput>(write("short.stl", bytes),
                             "truncated: header promises 12 facets, file ends after 5");
}

TEST_F(ReadMesh, HeaderThatLies) {
  std::string more_vertices = ascii_square;
  more_vertices.replace(more_vertices.find("vertex 4"), 8, "vertex 9");
  expect_error<InvalidInput>(write("lying_count.ply", more_vertices), "header promises 9 vertices");
  std::string huge = ascii_square;
  huge.replace(huge.find("vertex 4"), 8, "vertex 1000000000000");
  expect_error<InvalidInput>(write("huge_count.ply", huge), "more than 32-bit indices");
  std::string malformed = ascii_square;
  malformed.replace(malformed.find("property float y"), 16, "property floaty y");
  expect_error<InvalidInput>(write("bad_type.ply", malformed), "header line 6: unknown property type");
  std::string no_z = ascii_square;
  no_z.replace(no_z.find("property float z\n"), 17, "");
  expect_error<InvalidInput>(write("no_z.ply", no_z), "no 'z' property");
  std::string no_list = ascii_square;
  no_list.replace(no_list.find("property list uchar int vertex_indices"), 38, "property int vertex_indices");
  expect_error<InvalidInput>(write("no_list.ply", no_list), "face has no vertex_indices list");
  expect_error<InvalidInput>(write("lying.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n"),
                             "truncated: header promises 5 vertices, file ends after 3");
  std::string huge_binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) put(huge_binary, static_cast<float>(i % 4 == 0));
  expect_error<InvalidInput>(write("huge_faces.ply", huge_binary),
                             "promises 4000000000 faces, file ends after 0");
}

TEST_F(ReadMesh, OutOfRangeIndex) {
  std::string bad = ascii_square;
  bad.replace(bad.find("3 0 2 3"), 7, "3 0 2 7");
  expect_error<InvalidInput>(write("range.ply", bad), "face 1 uses vertex 7, but there are only 4 vertices");
  expect_error<InvalidInput>(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                             "face 0 uses vertex 3, but there are only 3 vertices");
  expect_error<InvalidInput>(write("relative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"),
                             "before the first vertex");
  std::string negative = ascii_square;
  negative.replace(negative.find("3 0 2 3"), 7, "3 0 -2 3");
  expect_error<InvalidInput>(write("negative.ply", negative), "face 1 has invalid vertex index -2");
}

TEST_F(ReadMesh, BinaryPlyTrianglesAndAQuadAndANegativeIndex) {
  // The common binary layout (`list uchar int`): triangles, a quad among
  // them fan-triangulated in place, and the first face with a negative
  // index named.
  const auto square = [](const std::vector<std::vector<std::int32_t>>& faces) {
    std::string bytes = fmt::format(
        "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        faces.size());
    for (const Vec3& p : std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}})
      for (int axis = 0; axis < 3; ++axis) put(bytes, p[axis]);
    for (const auto& face : faces) {
      put(bytes, static_cast<std::uint8_t>(face.size()));
      for (std::int32_t v : face) put(bytes, v);
    }
    return bytes;
  };
  EXPECT_EQ(read_mesh(write("triangles.ply", square({{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}))).mesh.triangles,
            (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}));
  const LoadedMesh mixed = read_mesh(write("mixed.ply", square({{1, 4, 2}, {0, 1, 2, 3}})));
  EXPECT_EQ(mixed.mesh.triangles, (std::vector<Triangle>{{1, 4, 2}, {0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(mixed.cleaning.file_faces, 2u);
  expect_error<InvalidInput>(write("negative.ply", square({{0, 1, 2}, {0, -2, 3}, {1, -4, 2}})),
                             "face 1 has invalid vertex index -2");
}

TEST_F(ReadMesh, NonFiniteCoordinate) {
  expect_error<InvalidInput>(write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"),
                             "vertex 1 has a non-finite coordinate");
  std::string inf = ascii_square;
  inf.replace(inf.find("0 1 0\n"), 6, "0 1 inf\n");
  expect_error<InvalidInput>(write("inf.ply", inf), "vertex 3 has a non-finite coordinate");
  std::string stl = binary_stl_cube();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(stl.data() + 84 + 50 * 2 + 12 + 4, &nan, sizeof nan);
  expect_error<InvalidInput>(write("nan.stl", stl), "facet 2 has a non-finite coordinate");
}

TEST_F(ReadMesh, NoTriangles) {
  std::string no_faces = ascii_square;
  no_faces.replace(no_faces.find("element face 2"), 14, "element face 0");
  expect_error<InvalidInput>(write("points.ply", no_faces), "no triangles");
  expect_error<InvalidInput>(write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"),
                             "no triangles (2 dropped as degenerate)");
}

TEST_F(ReadMesh, FaceWithFewerThanThreeCorners) {
  expect_error<InvalidInput>(write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n"),
                             "face 1 has 2 corners, fewer than 3");
}

TEST_F(ReadMesh, MalformedNumbers) {
  expect_error<InvalidInput>(write("word.obj", "v 0 0 0\nv 1 zero 0\n"),
                             "line 2: malformed vertex coordinate 'zero'");
  expect_error<InvalidInput>(write("short.obj", "v 0 0\n"), "line 1: vertex needs three coordinates");
  expect_error<InvalidInput>(write("bad.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 x\n"),
                             "line 4: malformed vertex 'x'");
}

}  // namespace
}  // namespace sherd
