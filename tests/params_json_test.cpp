// Parameters as JSON (report/params_json.h): a file written by
// params_to_json reads back the same, and every way a parameters file can
// be wrong is one of sherd's errors naming the file, never a JSON library
// or file system exception.
#include "sherd/report/params_json.h"

#include "sherd/errors.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace sherd {
namespace {

namespace fs = std::filesystem;

class ParamsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sherd_params_json_" +
                                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                                        "_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  /// Expects read_params_file(path) to throw exactly E, one line naming the
  /// file and containing `problem`.
  template <class E>
  static void expect_error(const fs::path& path, const std::string& problem) {
    try {
      (void)read_params_file(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const E& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(problem), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not the sherd error expected: " << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(ParamsFile, WrittenParametersReadBack) {
  SegmentParams params;
  params.growing.beta = 9.5;
  params.noise.min_vertices = 7;
  params.threshold.fixed = 0.03;
  const SegmentParams read = read_params_file(write("p.json", params_to_json(params).dump()));
  EXPECT_EQ(params_to_json(read), params_to_json(params));
  // A report holds them under "parameters".
  const nlohmann::json report{{"parameters", params_to_json(params)}, {"faces", nlohmann::json::array()}};
  EXPECT_EQ(params_to_json(read_params_file(write("report.json", report.dump()))), params_to_json(params));
}

TEST_F(ParamsFile, MissingOrUnreadableIsAnIoError) {
  expect_error<IoError>(dir_ / "absent.json", "cannot open parameters file: No such file");
  fs::create_directories(dir_ / "folder.json");
  expect_error<IoError>(dir_ / "folder.json", "is a folder");
  fs::create_symlink(dir_ / "loop.json", dir_ / "loop.json");
  expect_error<IoError>(dir_ / "loop.json", "cannot open parameters file: Too many levels of symbolic links");
}

TEST_F(ParamsFile, MalformedJsonSaysWhereInItsOwnWords) {
  expect_error<InvalidInput>(write("cut.json", "{\"beta\": 9.5,\n"), "not valid JSON: parse error at line 2");
  try {
    (void)read_params_file(dir_ / "cut.json");
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
  }
  expect_error<InvalidInput>(write("empty.json", ""), "not valid JSON");
}

TEST_F(ParamsFile, WrongValuesNameTheParameter) {
  expect_error<InvalidInput>(write("unknown.json", R"({"betta": 9.5})"), "unknown parameter betta");
  expect_error<InvalidInput>(write("type.json", R"({"beta": "nine"})"), "parameter beta has the wrong type (string)");
  expect_error<InvalidInput>(write("list.json", R"([1, 2])"), "parameters must be a JSON object");
  expect_error<InvalidInput>(write("threshold.json", R"({"fit_threshold": true})"), "fit_threshold must be a number");
  // Integers that the field cannot hold are refused, not wrapped around.
  expect_error<InvalidInput>(write("negative.json", R"({"analysis_vertices": -1})"),
                             "parameter analysis_vertices = -1 is out of range");
  expect_error<InvalidInput>(write("huge.json", R"({"smoothing_iterations": 99999999999})"),
                             "parameter smoothing_iterations = 99999999999 is out of range");
  // In range for its type but not for the method: validate() says so.
  expect_error<InvalidInput>(write("tau.json", R"({"tau": 1.5})"), "tau");
}

TEST(ParamsJson, FromJsonThrowsInvalidParams) {
  SegmentParams params;
  EXPECT_THROW(params_from_json(nlohmann::json::parse(R"({"analysis_vertices": -30000})"), params), InvalidParams);
  params_from_json(nlohmann::json::parse(R"({"analysis_vertices": 40000, "merge_similar": false})"), params);
  EXPECT_EQ(params.resampling.analysis_vertices, 40000u);
  EXPECT_FALSE(params.merging.similar_normals);
}

}  // namespace
}  // namespace sherd
