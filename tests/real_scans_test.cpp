// End to end on the real laser scans of ../shared/data/real/ (Huang et al.,
// SIGGRAPH 2006), or of the folder SHERD_REAL_DATA names, when they are
// there. They carry no labels, so the tests check what holds without them:
// every face is one connected region, runs repeat exactly, the large
// smooth planar face of brick_part02 comes out as one original face, and
// the README shows the line sherd prints for it.
#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

namespace sherd {
namespace {

namespace fs = std::filesystem;

/// The folder of the scans: $SHERD_REAL_DATA, else ../shared/data/real.
fs::path real_data() {
  if (const char* env = std::getenv("SHERD_REAL_DATA")) return env;
  return SHERD_REAL_DATA;
}

/// A test on the scan `name`: skipped, with a line that says why and how to
/// point the tests at the scans, when the scan is not there; failed instead
/// when SHERD_REAL_DATA names the folder, for the scans were asked for.
class RealData : public ::testing::Test {
 protected:
  void require(const std::string& name) {
    path_ = real_data() / name;
    if (fs::exists(path_)) return;
    const char* env = std::getenv("SHERD_REAL_DATA");
    const std::string why = fmt::format(
        "{}{} holds no {}: these tests need the scans of the SIGGRAPH 2006 \"3D puzzles\" (brick_part02.obj, "
        "cake_part04.obj, head_part01.obj, venus_part02.obj; in this project's shared/data/real); set "
        "SHERD_REAL_DATA to the folder that holds them",
        env ? "SHERD_REAL_DATA=" : "", real_data().string(), name);
    if (env) FAIL() << why;
    GTEST_SKIP() << why;
  }
  fs::path path_;
};

class RealScan : public RealData, public ::testing::WithParamInterface<const char*> {
 protected:
  void SetUp() override { require(GetParam()); }
};

TEST_P(RealScan, EveryFaceIsOneConnectedRegion) {
  const LoadedMesh in = read_mesh(path_);
  const SegmentResult r = segment(in.mesh);
  const Csr neighbours = vertex_neighbours(in.mesh);
  std::vector<int> components(r.labels.count, 0);
  std::vector<std::uint8_t> seen(in.mesh.vertex_count(), 0);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t v = 0; v < in.mesh.vertex_count(); ++v) {
    const std::int32_t f = r.labels.face_of_vertex[v];
    if (f < 0 || seen[v]) continue;
    ++components[f];
    seen[v] = 1;
    stack.assign(1, v);
    while (!stack.empty()) {
      const std::uint32_t w = stack.back();
      stack.pop_back();
      for (std::uint32_t u : neighbours[w])
        if (!seen[u] && r.labels.face_of_vertex[u] == f) seen[u] = 1, stack.push_back(u);
    }
  }
  for (std::int32_t f = 0; f < r.labels.count; ++f) EXPECT_EQ(components[f], 1) << "face " << f;
  EXPECT_GE(r.labels.count, 2);
}

TEST_P(RealScan, RunsRepeatExactly) {
  const LoadedMesh in = read_mesh(path_);
  const SegmentResult a = segment(in.mesh);
  const SegmentResult b = segment(in.mesh);
  EXPECT_EQ(a.labels.face_of_vertex, b.labels.face_of_vertex);
  EXPECT_EQ(a.fracture, b.fracture);
  EXPECT_EQ(a.roughness, b.roughness);
  ASSERT_EQ(a.lines.size(), b.lines.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i) EXPECT_EQ(a.lines[i].vertices, b.lines[i].vertices);
}

INSTANTIATE_TEST_SUITE_P(Scans, RealScan,
                         ::testing::Values("brick_part02.obj", "cake_part04.obj", "head_part01.obj",
                                           "venus_part02.obj"));

class RealBrick : public RealData {
 protected:
  void SetUp() override { require("brick_part02.obj"); }
};

TEST_F(RealBrick, LargePlanarFaceIsOneOriginalFace) {
  const LoadedMesh in = read_mesh(path_);
  const Csr neighbours = vertex_neighbours(in.mesh);
  const double l = mean_edge_length(in.mesh, neighbours);
  // The plane was found once by RANSAC on the raw vertices (3000 trials,
  // inliers within 0.3 ℓ, refined by least squares): 1641 vertices, mean
  // residual 0.085 ℓ. Its interior: on-plane vertices whose whole 2-ring is
  // on the plane too.
  const Vec3 normal(0.0600139f, 0.9980997f, -0.0139739f);
  const double offset = 1.7385319;
  std::vector<std::uint8_t> on_plane(in.mesh.vertex_count());
  for (std::size_t v = 0; v < on_plane.size(); ++v)
    on_plane[v] = std::abs(in.mesh.positions[v].dot(normal) - offset) < 0.3 * l;
  std::vector<std::uint8_t> interior = on_plane;
  for (int ring = 0; ring < 2; ++ring) {
    std::vector<std::uint8_t> next = interior;
    for (std::size_t v = 0; v < next.size(); ++v)
      for (std::uint32_t u : neighbours[v]) next[v] &= interior[u];
    interior.swap(next);
  }
  const SegmentResult r = segment(in.mesh);
  std::map<std::int32_t, std::size_t> votes;
  std::size_t total = 0;
  for (std::size_t v = 0; v < interior.size(); ++v)
    if (interior[v]) ++votes[r.labels.face_of_vertex[v]], ++total;
  ASSERT_GT(total, 1000u);
  const auto best = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) { return a.second < b.second; });
  EXPECT_EQ(best->second, total) << "the plane's interior is split over " << votes.size() << " faces";
  EXPECT_FALSE(r.fracture[best->first]);
  // And the face is that plane, not the plane plus its neighbours.
  std::size_t face_size = 0;
  for (std::int32_t f : r.labels.face_of_vertex) face_size += f == best->first;
  EXPECT_LT(face_size, 1.3 * 1756);
}

TEST_F(RealBrick, ReadmeShowsTheLineSegmentPrintsForIt) {
  // README's "Segmenting your scans" shows what `sherd segment
  // brick_part02.obj` prints, timing aside.
  std::ifstream readme(SHERD_SOURCE_DIR "/README.md");
  std::string shown;
  for (std::string line; std::getline(readme, line) && shown.empty();)
    if (line.starts_with("brick_part02.obj: ")) shown = line;
  ASSERT_FALSE(shown.empty()) << "README.md has no example line for brick_part02.obj";
  const fs::path out = fs::temp_directory_path() / "sherd-readme-line";
  const std::string command = "cd '" + real_data().string() + "' && " + SHERD_CLI + " segment brick_part02.obj -o '" +
                              out.string() + "' > '" + out.string() + ".txt'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream printed_file(out.string() + ".txt");
  std::string printed;
  std::getline(printed_file, printed);
  fs::remove_all(out);
  fs::remove(out.string() + ".txt");
  const std::regex seconds(", [0-9.]+ s");
  EXPECT_EQ(std::regex_replace(printed, seconds, ", T s"), std::regex_replace(shown, seconds, ", T s"));
}

}  // namespace
}  // namespace sherd
