// The README's layout table matches the tree: every folder it lists exists, and every library
// folder of the tree (a folder with a CMakeLists.txt, at the top level or under experiments/) and
// every other top-level folder is listed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace g2dp {
namespace {

namespace fs = std::filesystem;

std::set<std::string> ListedFolders() {
  std::ifstream in(std::string(G2DP_SOURCE_DIR) + "/README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const size_t start = readme.find("## Layout");
  const size_t end = readme.find("\n## ", start + 1);
  const std::string section = readme.substr(start, end - start);
  std::set<std::string> folders;
  const std::regex row(R"(\n\| `([a-z_/]+)/` \|)");
  for (std::sregex_iterator it(section.begin(), section.end(), row), last; it != last; ++it) {
    folders.insert((*it)[1]);
  }
  return folders;
}

TEST(ReadmeLayoutTest, TableMatchesTheFolders) {
  const fs::path root = G2DP_SOURCE_DIR;
  const std::set<std::string> listed = ListedFolders();
  ASSERT_FALSE(listed.empty()) << "no layout table in README.md";
  for (const std::string& folder : listed) {
    EXPECT_TRUE(fs::is_directory(root / folder)) << "README lists missing folder " << folder;
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name[0] == '.' || name.rfind("build", 0) == 0 || name == "data" ||
        name == "runs" || name == "results" || name == "experiments" || name == "tools" ||
        name == "docs" || name == "cmake") {
      continue;
    }
    EXPECT_TRUE(listed.count(name)) << "folder " << name << " is not in the README's layout";
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(root / "experiments")) {
    if (!entry.is_directory()) continue;
    const std::string name = "experiments/" + entry.path().filename().string();
    if (fs::exists(entry.path() / "CMakeLists.txt") || name == "experiments/configs") {
      EXPECT_TRUE(listed.count(name)) << name << " is not in the README's layout";
    }
  }
}

}  // namespace
}  // namespace g2dp
