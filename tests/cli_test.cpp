// End to end through the command line: `sherd segment` on files written
// here, the file contract of its outputs, several inputs at once, saved
// parameters, and one test per bad-input case (a clear line naming
// the file, a non-zero exit, no output left behind).
#include "sherd/io/read_mesh.h"
#include "sherd/io/write_mesh.h"
#include "sherd/report/write_html.h"

#include "shapes.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace sherd {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sherd-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun sherd(const std::string& args) {
    const std::string command = std::string(SHERD_CLI) + " " + args + " >" + (dir_ / "stdout").string() + " 2>" +
                                (dir_ / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Writes in/`name` (its folders created).
  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / "in" / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  fs::path write_box(const std::string& name) {
    auto builder = test::box_with_rough_top(1.0, 0.8, 0.5, 0.04, 1.0);
    const fs::path p = dir_ / "in" / name;
    fs::create_directories(p.parent_path());
    write_ply(p, builder.mesh(), {});
    return p;
  }
  /// The box with its true faces: vertex properties gt_facet (its side) and
  /// gt_fracture (1 on the rough top).
  fs::path write_labelled_box(const std::string& name) {
    auto builder = test::box_with_rough_top(1.0, 0.8, 0.5, 0.05, 1.0);
    std::vector<std::int32_t> facet(builder.patch_of_vertex().begin(), builder.patch_of_vertex().end());
    std::vector<std::uint8_t> fracture(facet.size());
    for (std::size_t v = 0; v < facet.size(); ++v) fracture[v] = facet[v] == 1;
    const std::vector<PlyVertexProperty> labels = {{"gt_facet", std::span<const std::int32_t>(facet)},
                                                   {"gt_fracture", std::span<const std::uint8_t>(fracture)}};
    const fs::path p = dir_ / "in" / name;
    write_ply(p, builder.mesh(), labels);
    return p;
  }
  std::size_t files_in(const fs::path& d) {
    if (!fs::exists(d)) return 0;
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(Cli, SegmentWritesTheThreeFilesOfTheContract) {
  const fs::path in = write_box("frag.ply");
  const CliRun r = sherd("segment " + in.string() + " -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("frag.ply: 6 faces (1 fracture)"), std::string::npos) << r.out;
  // Repairs are mentioned only when there were some.
  EXPECT_EQ(r.out.find("welded"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("re-oriented"), std::string::npos) << r.out;
  const std::string ply = slurp(dir_ / "out" / "frag.segmented.ply");
  for (const char* line : {"format binary_little_endian 1.0", "property float x", "property int segment",
                           "property uchar fracture", "property uchar edge", "property float roughness",
                           "property uchar red", "property uchar green", "property uchar blue",
                           "property float fit_residual"})
    EXPECT_NE(ply.find(line), std::string::npos) << line;
  const std::string obj = slurp(dir_ / "out" / "frag.edges.obj");
  EXPECT_NE(obj.find("\nl "), std::string::npos);
  const auto report = nlohmann::json::parse(slurp(dir_ / "out" / "frag.json"));
  EXPECT_EQ(report["summary"]["faces"], 6);
  EXPECT_EQ(report["summary"]["fracture_faces"], 1);
  EXPECT_EQ(report["cleaning"]["welded_vertices"], 0);
  EXPECT_EQ(report["cleaning"]["flipped_triangles"], 0);
  // The outline of the rough top is its rim, 2·(1 + 0.8) = 3.6 long; a
  // corner where the seam wobbles may cut one of its four sides in two.
  double outline = 0;
  for (const auto& line : report["lines"])
    if (line["kind"] == "outline") outline += line["length"].get<double>();
  EXPECT_NEAR(outline, 3.6, 0.3);
  EXPECT_GE(report["summary"]["outline_lines"], 4);
  EXPECT_LE(report["summary"]["outline_lines"], 6);
  EXPECT_EQ(report["faces"].size(), 6u);
  EXPECT_TRUE(report["roughness_threshold"]["automatic"].get<bool>());
  EXPECT_TRUE(report["fit_threshold"]["automatic"].get<bool>());
  EXPECT_TRUE(report["timings_s"].contains("region_growing"));
  EXPECT_EQ(files_in(dir_ / "out"), 3u);
}

TEST_F(Cli, FolderOfInputsRunsInParallelAndOneFailureDoesNotStopTheOthers) {
  write_box("a.ply");
  write_box("b.ply");
  write("c.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  const CliRun r = sherd("segment " + (dir_ / "in").string() + " -j 2 -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("a.ply:"), std::string::npos);
  EXPECT_NE(r.out.find("b.ply:"), std::string::npos);
  EXPECT_NE(r.err.find("c.obj"), std::string::npos);
  EXPECT_EQ(files_in(dir_ / "out"), 6u);
}

TEST_F(Cli, SavedParametersAreReadAndFlagsOverrideThem) {
  const fs::path in = write_box("frag.ply");
  write("params.json", R"({"beta": 9.5, "roughness_threshold": 0.05, "gamma": 15})");
  const CliRun r = sherd("segment " + in.string() + " --params " + (dir_ / "in" / "params.json").string() +
                      " --gamma 25 -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(dir_ / "out" / "frag.json"));
  EXPECT_EQ(report["parameters"]["beta"], 9.5);
  EXPECT_EQ(report["parameters"]["gamma"], 25.0);
  EXPECT_EQ(report["roughness_threshold"]["value"], 0.05);
  EXPECT_FALSE(report["roughness_threshold"]["automatic"].get<bool>());
}

TEST_F(Cli, FitThresholdFlagIsANumberOrAuto) {
  const fs::path in = write_box("frag.ply");
  write("params.json", R"({"fit_threshold": 0.002})");
  const std::string params = " --params " + (dir_ / "in" / "params.json").string();
  CliRun r = sherd("segment " + in.string() + params + " --fit-threshold 0.004 -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto report = nlohmann::json::parse(slurp(dir_ / "out" / "frag.json"));
  EXPECT_EQ(report["fit_threshold"]["value"], 0.004);
  EXPECT_EQ(report["parameters"]["fit_threshold"], 0.004);
  r = sherd("segment " + in.string() + params + " --fit-threshold auto -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  report = nlohmann::json::parse(slurp(dir_ / "out" / "frag.json"));
  EXPECT_TRUE(report["fit_threshold"]["automatic"].get<bool>());
  r = sherd("segment " + in.string() + " --fit-threshold 0.004x -o " + (dir_ / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--fit-threshold must be a number or auto"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownParameterInFileIsAnError) {
  const fs::path in = write_box("frag.ply");
  write("params.json", R"({"betta": 9.5})");
  const CliRun r = sherd("segment " + in.string() + " --params " + (dir_ / "in" / "params.json").string() + " -o " +
                      (dir_ / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("params.json"), std::string::npos);
  EXPECT_NE(r.err.find("betta"), std::string::npos);
}

TEST_F(Cli, HelpListsEveryParameterWithItsDefault) {
  const CliRun r = sherd("segment --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag : {"--omega FLOAT=0.7", "--beta FLOAT=", "--gamma FLOAT=", "--rho FLOAT=", "--tau FLOAT=0.5",
                           "--ball-radius FLOAT=", "--roughness-threshold TEXT=auto", "--noise-face-size INT=10",
                           "--smoothing-iterations INT=3", "--params", "-j,--jobs"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST_F(Cli, OddButValidMeshesGiveAResultAndAWarning) {
  // Odd but valid: one plane, a single triangle, two loose pieces and a non-manifold
  // fan are valid: each gets its three files, exit 0, and a warning.
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write("fan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 2 3\nf 1 2 4\nf 1 2 5\n");
  write("pieces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf 1 2 3\nf 4 5 6\n");
  auto plane = test::box(1.0, 1.0, 1.0, 0.1).mesh();
  plane.triangles.resize(2 * 10 * 10);  // the −z side only
  write_ply(dir_ / "in" / "plane.ply", plane, {});
  const CliRun r = sherd("segment " + (dir_ / "in").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(dir_ / "out"), 12u);
  for (const char* name : {"tri", "fan", "pieces", "plane"}) {
    const auto report = nlohmann::json::parse(slurp(dir_ / "out" / (std::string(name) + ".json")));
    EXPECT_FALSE(report["warnings"].empty()) << name;
    EXPECT_EQ(report["summary"]["fracture_faces"], 0) << name;
  }
  // The plane's unused box vertices are reported and labelled -1.
  const auto report = nlohmann::json::parse(slurp(dir_ / "out" / "plane.json"));
  EXPECT_GT(report["cleaning"]["unreferenced_vertices"].get<int>(), 0);
  EXPECT_EQ(report["summary"]["faces"], 1);
}

constexpr const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST_F(Cli, SameNamesFromTwoFoldersAreRefusedBeforeAnyWorkNotOverwritten) {
  const fs::path a = write_box("trenchA/frag.ply"), b = write_box("trenchB/frag.ply"), c = write_box("c.ply");
  const CliRun r = sherd("segment " + a.string() + " " + b.string() + " " + c.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  // Each refused input names the other; the third goes on.
  EXPECT_NE(r.err.find(a.string() + ": not segmented: its results " + (dir_ / "out" / "frag").string() +
                       ".* would overwrite those of " + b.string()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(b.string() + ": not segmented"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("1 of 3 fragments segmented"), std::string::npos) << r.out;
  EXPECT_EQ(files_in(dir_ / "out"), 3u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "c.json"));
}

TEST_F(Cli, AFolderIsWalkedWithItsSubfoldersMirroredUnderTheOutput) {
  write_box("trenchA/frag.ply");
  write_box("trenchB/frag.ply");
  write_box("trenchB/box 3/frag.ply");
  write("notes.txt", "not a mesh\n");
  const CliRun r = sherd("segment " + (dir_ / "in").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3 of 3 fragments segmented"), std::string::npos) << r.out;
  for (const char* sub : {"trenchA", "trenchB", "trenchB/box 3"}) {
    EXPECT_EQ(files_in(dir_ / "out" / sub), std::string(sub) == "trenchB" ? 4u : 3u) << sub;
    const auto report = nlohmann::json::parse(slurp(dir_ / "out" / sub / "frag.json"));
    EXPECT_EQ(report["input"], (dir_ / "in" / sub / "frag.ply").string());
  }
}

TEST_F(Cli, OneScanInTwoFormatsGetsTwoResultSetsNamedWithTheirExtension) {
  write("frag.obj", kTriangle);
  write_box("frag.ply");
  write_box("other.ply");
  const CliRun r = sherd("segment " + (dir_ / "in").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(dir_ / "out"), 9u);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "out" / "frag.obj.json"))["mesh"]["vertices"], 3);
  EXPECT_GT(nlohmann::json::parse(slurp(dir_ / "out" / "frag.ply.json"))["mesh"]["vertices"], 1000);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "frag.ply.segmented.ply"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "other.json"));  // no clash, the usual name
}

TEST_F(Cli, AFolderWalkSkipsHiddenFilesForksAndItsOwnResults) {
  write_box("frag.ply");
  write(".hidden.ply", "not a mesh");
  write("._frag.ply", "\x00\x05\x16\x07 macOS resource fork");
  write(".git/x.obj", "not a mesh");
  const std::string in = (dir_ / "in").string();
  // Results into the input folder, twice: the second run reads only frag.ply.
  CliRun r = sherd("segment " + in + " -o " + in);
  ASSERT_EQ(r.status, 0) << r.err;
  r = sherd("segment " + in + " -o " + in);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "in" / "frag.segmented.segmented.ply"));
  EXPECT_EQ(files_in(dir_ / "in"), 7u);  // frag.ply, its 3 results, the hidden file, the fork and .git
}

TEST_F(Cli, AMissingPathOrADanglingLinkStopsOnlyItself) {
  const fs::path a = write_box("a.ply");
  fs::create_symlink(dir_ / "in" / "moved.ply", dir_ / "in" / "link.ply");
  write_box("folder/b.ply");
  fs::create_symlink(dir_ / "gone.obj", dir_ / "in" / "folder" / "gone.obj");
  const CliRun r = sherd("segment " + (dir_ / "in" / "absent.ply").string() + " " + a.string() + " " +
                         (dir_ / "in" / "link.ply").string() + " " + (dir_ / "in" / "folder").string() + " -o " +
                         (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("absent.ply: no such file or folder"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link.ply: dangling link (to " + (dir_ / "in" / "moved.ply").string()), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("gone.obj: dangling link"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
  EXPECT_NE(r.out.find("2 of 5 fragments segmented"), std::string::npos) << r.out;
  EXPECT_EQ(files_in(dir_ / "out"), 6u);
}

TEST_F(Cli, AResultSetThatCannotBeWrittenWholeIsRemovedWithItsEarlierJson) {
  const fs::path in = write_box("frag.ply");
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "frag.json") << "{}\n";  // from an earlier run
  fs::create_directories(dir_ / "out" / "frag.edges.obj");  // the OBJ cannot take its place
  const CliRun r = sherd("segment " + in.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("frag.edges.obj"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "frag.segmented.ply"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "frag.json"));
}

TEST_F(Cli, AnIncompleteResultSetFromAnEarlierRunIsReported) {
  const fs::path in = write_box("frag.ply");
  fs::create_directories(dir_ / "out" / "sub");
  std::ofstream(dir_ / "out" / "sub" / "old.segmented.ply") << "ply\n";
  std::ofstream(dir_ / "out" / "whole.segmented.ply") << "ply\n";
  std::ofstream(dir_ / "out" / "whole.json") << "{}\n";
  const CliRun r = sherd("segment " + in.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "sherd: warning: " + (dir_ / "out" / "sub" / "old").string() +
                       ".*: incomplete result set from an earlier run (its .json is missing); segment its input "
                       "again, or delete it\n");
}

TEST_F(Cli, AFileNameThatIsNotUtf8KeepsItsNameOnDiskAndAReadableJson) {
  const std::string name = "scherbe_\xe9\xfc";
  const fs::path in = write_box(name + ".ply");
  const CliRun r = sherd("segment '" + in.string() + "' -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(files_in(dir_ / "out"), 3u);
  const auto report = nlohmann::json::parse(slurp(dir_ / "out" / (name + ".json")));
  EXPECT_EQ(report["input"], (dir_ / "in").string() + "/scherbe_\xef\xbf\xbd\xef\xbf\xbd.ply");  // U+FFFD twice
}

TEST_F(Cli, EvalWritesItsJsonForAFileNameThatIsNotUtf8) {
  write_labelled_box("scherbe_\xe9.ply");
  const std::string in = (dir_ / "in").string(), out = (dir_ / "out").string();
  ASSERT_EQ(sherd("segment " + in + " -o " + out).status, 0);
  const CliRun r = sherd("eval " + in + " " + out + " --json " + (dir_ / "scores.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto scores = nlohmann::json::parse(slurp(dir_ / "scores.json"));
  EXPECT_EQ(scores["fragments"][0]["name"], "scherbe_\xef\xbf\xbd");
}

TEST_F(Cli, AFileNameThatIsNotUtf8GetsItsPage) {
  // The page carries the report as JSON: the name's bytes that are not
  // UTF-8 are U+FFFD there, as in NAME.json, not an internal error.
  if (!html_viewer_available()) GTEST_SKIP() << "this build has no 3D viewer";
  const fs::path in = write_box("scherbe_\xe9.ply");
  const CliRun r = sherd("segment '" + in.string() + "' --html -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string page = slurp(dir_ / "out" / "scherbe_\xe9.html");
  EXPECT_NE(page.find("scherbe_\xef\xbf\xbd"), std::string::npos);
}

TEST_F(Cli, PathsTheFileSystemCannotFollowAreOneLineNamingThem) {
  // A link to itself: every question about it fails with ELOOP. Each
  // command says so in its one line, not as an internal error.
  const fs::path box = write_box("box.ply");
  const fs::path loop = dir_ / "in" / "loop";
  fs::create_symlink(loop, loop);
  const std::vector<std::pair<std::string, std::string>> runs{
      {"segment " + box.string() + " -o " + (loop / "out").string(), "cannot create output folder"},
      {"eval " + loop.string() + " " + box.string(), "cannot open"},
      {"eval " + box.string() + " " + loop.string(), "Too many levels of symbolic links"},
  };
  for (const auto& [args, problem] : runs) {
    const CliRun r = sherd(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(loop.string()), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
}

TEST_F(Cli, EachFragmentsLineIsPrintedAsItFinishesWithoutATerminal) {
  const fs::path a = write_box("a.ply");
  // The second input is a pipe that stays empty until a's line has come
  // through sherd's stdout, itself a pipe: a line held back until the batch
  // is done never comes, and the test feeds the pipe after 60 s to end it.
  const fs::path later = dir_ / "in" / "later.ply";
  ASSERT_EQ(::mkfifo(later.c_str(), 0600), 0);
  const std::string command =
      std::string(SHERD_CLI) + " segment " + a.string() + " " + later.string() + " -j 2 -o " + (dir_ / "out").string();
  FILE* out = ::popen(command.c_str(), "r");
  ASSERT_NE(out, nullptr);
  std::string seen;
  pollfd ready{::fileno(out), POLLIN, 0};
  while (seen.find('\n') == std::string::npos && ::poll(&ready, 1, 60000) > 0) {
    char buffer[4096];
    const ::ssize_t got = ::read(::fileno(out), buffer, sizeof buffer);
    if (got <= 0) break;
    seen.append(buffer, static_cast<std::size_t>(got));
  }
  EXPECT_EQ(seen.rfind(a.string() + ": 6 faces", 0), 0u) << seen;
  std::ofstream(later, std::ios::binary) << slurp(a);
  char rest[4096];
  while (std::fread(rest, 1, sizeof rest, out) > 0) {
  }
  EXPECT_EQ(::pclose(out), 0);
}

TEST_F(Cli, CalibrateSaysHowFarItHasCome) {
  write_labelled_box("labelled.ply");
  const CliRun r = sherd("calibrate " + (dir_ / "in" / "labelled.ply").string() + " --rounds 1 -o " +
                         (dir_ / "tuned.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("calibrating on 1 fragments: up to 1 rounds of 63 evaluations\n"), std::string::npos) << r.err;
  for (const char* axis : {"fit_threshold", "roughness_threshold", "tau", "beta", "gamma", "rho", "omega"})
    EXPECT_NE(r.err.find(fmt::format("round 1, {}: best ", axis)), std::string::npos) << axis << "\n" << r.err;
  EXPECT_NE(r.err.find("(objective "), std::string::npos);
  EXPECT_NE(r.err.find("; 63 evaluations done\n"), std::string::npos) << r.err;
}

TEST_F(Cli, AMistypedSubcommandOrFlagIsNamed) {
  CliRun r = sherd("segmnt x.ply -o out");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.err, "sherd: unknown subcommand 'segmnt' (did you mean segment?); the subcommands are segment, synth, "
                   "eval, calibrate\n");
  const fs::path in = write_box("frag.ply");
  r = sherd("segment " + in.string() + " --betta 9 -o " + (dir_ / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.err, "sherd: unknown flag --betta (did you mean --beta?); sherd segment --help lists the flags\n");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, AWeakSplitSaysWhatToDoWithoutLabelledFragments) {
  // Every side noisy, the largest two at the middle amplitude and the
  // others a step below and above it: one population of roughness, no clear
  // split (separability 0.65 with this seed).
  std::mt19937 random(6);
  std::uniform_real_distribution<float> unit(-1, 1);
  const std::array<float, 6> level = {0, 0, -0.5f, 0.5f, -1, 1};
  auto builder = test::box(1.0, 0.8, 0.5, 0.04, [&](int side, const Vec3& p) {
    const float x = unit(random), y = unit(random), z = unit(random);
    return Vec3(p + 0.015f * std::pow(3.0f, level[side]) * Vec3(x, y, z));
  });
  write_ply(dir_ / "in" / "noisy.ply", builder.mesh(), {});
  const CliRun r = sherd("segment " + (dir_ / "in" / "noisy.ply").string() + " -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_NE(r.out.find("warning: weak roughness split"), std::string::npos) << r.out;
  for (const char* advice : {"too smooth to tell from the surface at this mesh resolution",
                             "histogram of fit_residual in the .segmented.ply", "give --fit-threshold between them",
                             "(automatic: 0.000"})
    EXPECT_NE(r.out.find(advice), std::string::npos) << advice << "\n" << r.out;
}

TEST_F(Cli, FragmentFarFromTheOriginGetsTheLabelsItGetsAtTheOrigin) {
  // Georeferenced coordinates put a fragment 10^5–10^6 m from 0, where float
  // resolves only 6 cm: the box with a rough top, at 0 and 10^6 m out, both
  // as double PLY. Same labels, and the positions written back exactly.
  auto builder = test::box_with_rough_top(1.0, 0.8, 0.5, 0.04, 1.0);
  const Mesh& mesh = builder.mesh();
  std::vector<Eigen::Vector3d> near, far;
  for (const Vec3& p : mesh.positions) {
    near.push_back(p.cast<double>());
    far.push_back(p.cast<double>() + Eigen::Vector3d(1e6, 2e6, 1e6));
  }
  write_ply(dir_ / "in" / "near.ply", mesh, {}, near);
  write_ply(dir_ / "in" / "far.ply", mesh, {}, far);
  const CliRun r = sherd("segment " + (dir_ / "in").string() + " -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const LoadedMesh at_zero = read_mesh(dir_ / "out" / "near.segmented.ply");
  const LoadedMesh far_out = read_mesh(dir_ / "out" / "far.segmented.ply");
  EXPECT_EQ(far_out.input_positions, far);
  for (const char* property : {"segment", "fracture", "edge"})
    EXPECT_EQ(far_out.vertex_properties.at(property), at_zero.vertex_properties.at(property)) << property;
}

TEST_F(Cli, UnweldedMixedOrientationMeshIsRepairedForTheAnalysisOnly) {
  // As textured scans are exported (every triangle its own corners) and as
  // merged repairs leave them (every other triangle turned over): the box
  // with a rough top still gives its six faces, the repairs are reported,
  // and the output keeps the input's vertices and triangles.
  const Mesh box = test::box_with_rough_top(1.0, 0.8, 0.5, 0.04, 1.0).mesh();
  Mesh loose;
  for (std::size_t t = 0; t < box.triangle_count(); ++t) {
    const auto first = static_cast<std::uint32_t>(loose.positions.size());
    for (const std::uint32_t c : box.triangles[t]) loose.positions.push_back(box.positions[c]);
    loose.triangles.push_back(t % 2 ? Triangle{first, first + 2, first + 1} : Triangle{first, first + 1, first + 2});
  }
  write_ply(dir_ / "in" / "loose.ply", loose, {});
  const CliRun r = sherd("segment " + (dir_ / "in" / "loose.ply").string() + " -o " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t welded = loose.vertex_count() - box.vertex_count(), turned = box.triangle_count() / 2;
  EXPECT_NE(r.out.find("loose.ply: 6 faces (1 fracture)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("; welded {} coincident vertices", welded)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("; re-oriented {} triangles", turned)), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("no fracture face"), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(slurp(dir_ / "out" / "loose.json"));
  EXPECT_EQ(report["cleaning"]["welded_vertices"], welded);
  EXPECT_EQ(report["cleaning"]["flipped_triangles"], turned);
  for (const auto& line : report["lines"])
    for (const auto& v : line["vertices"]) EXPECT_LT(v.get<std::size_t>(), loose.vertex_count());
  const LoadedMesh written = read_mesh(dir_ / "out" / "loose.segmented.ply");
  EXPECT_EQ(written.mesh.positions, loose.positions);
  EXPECT_EQ(written.mesh.triangles, loose.triangles);
}

/// One bad input: the run fails, stderr is one line naming the file and
/// containing `problem`, and nothing is left in the output folder.
void expect_rejected(Cli& cli, const CliRun& r, const std::string& file, const std::string& problem) {
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  (void)cli;
}

class BadInput : public Cli {
 protected:
  void check(const std::string& name, const std::string& bytes, const std::string& problem) {
    const fs::path in = write(name, bytes);
    const CliRun r = sherd("segment " + in.string() + " -o " + (dir_ / "out").string());
    expect_rejected(*this, r, name, problem);
    EXPECT_EQ(files_in(dir_ / "out"), 0u);
    EXPECT_EQ(slurp(in), bytes) << "the input must not be modified";
  }
};

std::string binary_ply_header(int vertices, int faces) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST_F(BadInput, TruncatedBinaryPly) { check("trunc.ply", binary_ply_header(100, 50) + std::string(40, '\0'), "truncated"); }
TEST_F(BadInput, HeaderThatLies) {
  check("lies.ply", "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        "lies.ply");
}
TEST_F(BadInput, OutOfRangeIndex) { check("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "vertex"); }
TEST_F(BadInput, NanCoordinate) { check("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "finite"); }
TEST_F(BadInput, NoFaces) { check("empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangles"); }
TEST_F(BadInput, UnknownFormat) { check("mesh.xyz", "hello world\n", "unknown"); }
TEST_F(BadInput, MissingFile) {
  const CliRun r = sherd("segment " + (dir_ / "in" / "absent.ply").string() + " -o " + (dir_ / "out").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("absent.ply"), std::string::npos) << r.err;
  EXPECT_EQ(files_in(dir_ / "out"), 0u);
}

TEST_F(Cli, AMessyCampaignComesOutWhole) {
  // What a lab's campaign folder looks like: trenches and boxes in
  // subfolders, the same file name in two of them, one scan in two formats,
  // a name from an old Windows archive, Finder's litter, a scan moved away
  // under its link, a copy cut short; the results go inside it, twice.
  write_box("trenchA/frag.ply");
  write("trenchA/frag.obj", kTriangle);
  write_box("trenchB/frag.ply");
  write_box("trenchB/box 3/scherbe_\xe9\xfc.ply");
  write(".DS_Store", "\x00\x00\x00\x01Bud1");
  write("trenchA/._frag.ply", "\x00\x05\x16\x07 resource fork");
  write(".trash/old.obj", "v 0 0 0\n");
  fs::create_symlink(dir_ / "elsewhere" / "gone.ply", dir_ / "in" / "trenchB" / "gone.ply");
  write("trenchB/cut.ply", binary_ply_header(100, 50) + std::string(40, '\0'));
  const fs::path results = dir_ / "in" / "results";
  const std::string command = "segment " + (dir_ / "in").string() + " -j 2 -o " + results.string();
  for (int run = 0; run < 2; ++run) {
    const CliRun r = sherd(command);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("trenchB/gone.ply: dangling link"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("trenchB/cut.ply: truncated"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
    const std::string in = (dir_ / "in").string();
    EXPECT_NE(r.out.find("4 of 6 fragments segmented, results in " + results.string() + "; not segmented: " + in +
                         "/trenchB/cut.ply, " + in + "/trenchB/gone.ply\n"),
              std::string::npos)
        << r.out;
    std::vector<std::string> written;
    for (const auto& entry : fs::recursive_directory_iterator(results))
      if (entry.is_regular_file()) written.push_back(fs::relative(entry.path(), results).string());
    std::sort(written.begin(), written.end());
    const std::vector<std::string> expected = {
        "trenchA/frag.obj.edges.obj", "trenchA/frag.obj.json", "trenchA/frag.obj.segmented.ply",
        "trenchA/frag.ply.edges.obj", "trenchA/frag.ply.json", "trenchA/frag.ply.segmented.ply",
        "trenchB/box 3/scherbe_\xe9\xfc.edges.obj", "trenchB/box 3/scherbe_\xe9\xfc.json",
        "trenchB/box 3/scherbe_\xe9\xfc.segmented.ply", "trenchB/frag.edges.obj", "trenchB/frag.json",
        "trenchB/frag.segmented.ply"};
    EXPECT_EQ(written, expected) << "run " << run;
  }
}

}  // namespace
}  // namespace sherd
