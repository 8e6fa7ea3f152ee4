#include "planning/graph_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "planning/text_format.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

// A two-node graph in the original library's text format: the root reached from one leaf.
constexpr const char* kGraph = "G 2 Goal\nStart 0\nGoal 0\nhGoal 1 Goal 1 -\nStart\n";

class GraphSourceTest : public testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("conchrc_graph_source_" + std::to_string(getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = folder_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  // The message LoadTextSpec refuses `path` with ("" when it loads).
  static std::string Refusal(const std::string& path) {
    try {
      LoadTextSpec(path);
    } catch (const GraphError& error) {
      return error.what();
    }
    return "";
  }
  fs::path folder_;
};

TEST_F(GraphSourceTest, ASymlinkLoopIsNamedNotAnInternalError) {
  const std::string a = (folder_ / "a.txt").string(), b = (folder_ / "b.txt").string();
  fs::create_symlink(b, a);
  fs::create_symlink(a, b);
  const std::string message = Refusal(a);
  EXPECT_THAT(message, HasSubstr(a));
  EXPECT_THAT(message, HasSubstr("symbolic links"));
}

TEST_F(GraphSourceTest, AFolderIsNamedAsAFolderNotAnEmptyFile) {
  const fs::path folder = folder_ / "graphs.txt";
  fs::create_directories(folder);
  const std::string message = Refusal(folder.string());
  EXPECT_THAT(message, HasSubstr("is a folder; expected a graph file"));
  EXPECT_THAT(message, testing::Not(HasSubstr("empty graph file")));
  try {
    LoadYamlSpec(folder.string());
    FAIL() << "expected GraphError";
  } catch (const GraphError& error) {
    EXPECT_THAT(error.what(), HasSubstr("is a folder"));
  }
}

TEST_F(GraphSourceTest, AMissingFileIsNamed) {
  EXPECT_THAT(Refusal((folder_ / "none.txt").string()), HasSubstr("no such file"));
}

// Files saved with a byte-order mark, with Windows or classic Mac line ends, read as the plain
// file does, line numbers included.
TEST_F(GraphSourceTest, ByteOrderMarkAndLineEndsReadLikeThePlainFile) {
  const GraphSpec plain = LoadTextSpec(Write("plain.txt", kGraph)).graphs.at(0);
  std::string crlf, cr;
  for (const char c : std::string(kGraph)) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    cr += c == '\n' ? '\r' : c;
  }
  for (const std::string& text : {"\xEF\xBB\xBF" + std::string(kGraph), crlf, cr}) {
    const GraphSpec read = LoadTextSpec(Write("variant.txt", text)).graphs.at(0);
    EXPECT_EQ(read.name, plain.name);
    EXPECT_EQ(read.root, plain.root);
    EXPECT_EQ(read.nodes.size(), plain.nodes.size());
    EXPECT_EQ(read.arcs.size(), plain.arcs.size());
  }
  // an error on line 3 is still reported on line 3 with CR-only line ends
  const std::string broken =
      Refusal(Write("broken.txt", "G 2 Goal\rStart 0\rGoal 0\r\rhGoal 1 Goal x -\rStart\r"));
  EXPECT_THAT(broken, HasSubstr("broken.txt:5"));
}

TEST(NormaliseGraphText, StripsTheMarkAndUnifiesLineEnds) {
  EXPECT_EQ(NormaliseGraphText("\xEF\xBB\xBF"
                               "a\r\nb\rc\n"),
            "a\nb\nc\n");
  EXPECT_EQ(NormaliseGraphText("a\r"), "a\n");
  EXPECT_EQ(NormaliseGraphText("plain\n"), "plain\n");
}

}  // namespace
}  // namespace conchrc::planning
