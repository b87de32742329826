// `sherd segment --render --html` end to end: the files per fragment, and
// for several inputs the index, failures first, each fragment linking to
// its page with its thumbnail.
#include "sherd/report/write_html.h"
#include "sherd/io/write_mesh.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sherd {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RenderCli, BatchWritesSheetsPagesThumbnailsAndAnIndexWithFailuresFirst) {
  if (!html_viewer_available()) GTEST_SKIP() << "built without the 3D viewer (SHERD_VIEWER=OFF): no --html";
  const fs::path dir = fs::temp_directory_path() / "sherd_render_cli_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "in");
  write_ply(dir / "in" / "box.ply", test::box_with_rough_top(4, 3, 2, 0.1, 1.5).mesh(), {});
  std::ofstream(dir / "in" / "bad.obj") << "v 0 0 0\nf 1 2 3\n";
  const std::string command = std::string(SHERD_CLI) + " segment -q " + (dir / "in").string() + " -o " +
                              (dir / "out").string() + " --render --render-size 800 --html > " +
                              (dir / "log").string() + " 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0) << "one input fails";
  for (const char* file : {"box.png", "box.thumb.png", "box.html", "box.json", "index.html"})
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  EXPECT_FALSE(fs::exists(dir / "out" / "bad.png"));
  EXPECT_EQ(read(dir / "out" / "box.png").substr(1, 3), "PNG");
  const std::string index = read(dir / "out" / "index.html");
  const auto bad = index.find("bad.obj"), box = index.find("box.ply");
  ASSERT_NE(bad, std::string::npos);
  ASSERT_NE(box, std::string::npos);
  EXPECT_LT(bad, box) << "the failure is listed first";
  EXPECT_NE(index.find("href=\"box.html\""), std::string::npos);
  EXPECT_NE(index.find("src=\"box.thumb.png\""), std::string::npos);
  const std::string page = read(dir / "out" / "box.html");
  EXPECT_NE(page.find("id=\"sherd-data\""), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos) << "nothing to fetch";
  fs::remove_all(dir);
}

TEST(RenderCli, IndexLinksIntoMirroredSubfolders) {
  const fs::path dir = fs::temp_directory_path() / "sherd_render_cli_subfolders";
  fs::remove_all(dir);
  fs::create_directories(dir / "in" / "trench A");
  write_ply(dir / "in" / "trench A" / "box.ply", test::box_with_rough_top(4, 3, 2, 0.1, 1.5).mesh(), {});
  write_ply(dir / "in" / "top.ply", test::box(4, 3, 2, 0.1).mesh(), {});
  const std::string command = std::string(SHERD_CLI) + " segment -q " + (dir / "in").string() + " -o " +
                              (dir / "out").string() + " --render --render-size 400 > " + (dir / "log").string() +
                              " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "trench A" / "box.png"));
  const std::string index = read(dir / "out" / "index.html");
  // A folder separator stays a separator; the space is encoded.
  EXPECT_NE(index.find("href=\"trench%20A/box.png\""), std::string::npos);
  EXPECT_NE(index.find("src=\"trench%20A/box.thumb.png\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(RenderCli, OneFileWritesNoIndex) {
  const fs::path dir = fs::temp_directory_path() / "sherd_render_cli_one";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_ply(dir / "box.ply", test::box_with_rough_top(4, 3, 2, 0.1, 1.5).mesh(), {});
  const std::string command = std::string(SHERD_CLI) + " segment -q " + (dir / "box.ply").string() + " -o " +
                              (dir / "out").string() + " --render > " + (dir / "log").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "box.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "index.html"));
  EXPECT_FALSE(fs::exists(dir / "out" / "box.thumb.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sherd
