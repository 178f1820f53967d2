// The CMake files name every source (no globbing): this catches a .cpp added to the tree
// but not to its list, which for a test file would otherwise never run.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace penumbra {
namespace {

namespace fs = std::filesystem;

// The words of a CMake file, split at whitespace and parentheses.
std::set<std::string> Words(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << file;
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (char& c : s)
    if (c == '(' || c == ')') c = ' ';
  std::set<std::string> words;
  std::istringstream split(s);
  for (std::string word; split >> word;) words.insert(word);
  return words;
}

// Every file under root/folder whose name ends in 'suffix' is named in 'words', as its path
// relative to root.
void ExpectListed(const std::set<std::string>& words, const fs::path& root, const std::string& folder,
                  const std::string& suffix, const std::string& cmakeFile) {
  int files = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root / folder)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.size() < suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    ++files;
    const std::string path = fs::relative(entry.path(), root).generic_string();
    EXPECT_TRUE(words.count(path)) << path << " is not in " << cmakeFile;
  }
  EXPECT_GT(files, 0) << folder;
}

TEST(CMakeLists, NameEverySource) {
  const fs::path source(PENUMBRA_SOURCE_DIR);
  const std::set<std::string> root = Words(source / "CMakeLists.txt");
  ExpectListed(root, source, "src/penumbra", ".cpp", "CMakeLists.txt");
  ExpectListed(root, source, "apps", ".cpp", "CMakeLists.txt");
  ExpectListed(root, source, "microbench", ".cpp", "CMakeLists.txt");
  ExpectListed(Words(source / "tests" / "CMakeLists.txt"), source / "tests", ".", "_test.cpp", "tests/CMakeLists.txt");
}

}  // namespace
}  // namespace penumbra
