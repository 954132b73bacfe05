#include "engine/io/json_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace egompc::engine;

TEST(JsonIo, SyntaxErrorsGiveLineAndColumn) {
  try {
    parse_json_text("{\n  \"a\": 1,\n  \"b\": ]\n}", "scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: invalid JSON at line 3, column 8"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_json_text("  \n ", "empty.json"), InputError);
}

TEST(JsonIo, NearestKeySuggestsTyposOnly) {
  EXPECT_EQ(nearest_key("delat", {"delta", "horizon", "goal"}), "delta");
  EXPECT_EQ(nearest_key("zzzzzz", {"delta", "horizon", "goal"}), "");
}

TEST(JsonIo, ReaderChecksTypesAndNamesPaths) {
  const Json j = Json::parse(R"({"n": 2.5, "v": [1, "x"], "s": 3})");
  ObjectReader r(j, "root");
  int n = 0;
  EXPECT_THROW(r.read("n", n), InputError);
  Eigen::VectorXd v;
  try {
    r.read("v", v);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "root.v[1]");
  }
  std::string s;
  EXPECT_THROW(r.read("s", s), InputError);
}

TEST(JsonIo, AtomicWriteLeavesNoTemporaryAndFailsCleanly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("egompc_json_io_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_file_atomically((dir / "a.json").string(), "{\"x\": 1}");
  std::ifstream in(dir / "a.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"x\": 1}");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_file_atomically((dir / "missing" / "b.json").string(), "x"), InputError);
  fs::remove_all(dir);
}
