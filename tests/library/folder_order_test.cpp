// The library's folders depend on each other one way (docs/design.md, section 2, "Folders"):
// every #include "penumbra/FOLDER/..." in src/penumbra/ names the file's own folder or one of
// a lower level, so that, for one, denoise/ builds without render/.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace penumbra {
namespace {

// The levels of docs/design.md: a folder may include the folders of lower levels only.
const std::map<std::string, int>& FolderLevels() {
  static const std::map<std::string, int> levels = {
      {"util", 1},  {"math", 1},    {"image", 2},  {"bsdf", 2},     {"lights", 2}, {"scene", 3},   {"ltc", 3},
      {"accel", 4}, {"denoise", 4}, {"render", 5}, {"temporal", 6}, {"study", 7},  {"profile", 7}, {"view", 7},
  };
  return levels;
}

TEST(FolderOrder, EveryIncludeGoesDown) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(PENUMBRA_SOURCE_DIR) / "src" / "penumbra";
  const std::string prefix = "#include \"penumbra/";
  int files = 0, includes = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string folder = fs::relative(entry.path(), root).begin()->string();
    ASSERT_TRUE(FolderLevels().count(folder))
        << "src/penumbra/" << folder << "/ has no level: add it to docs/design.md and to this test";
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(prefix, 0) != 0) continue;
      const size_t slash = line.find('/', prefix.size());
      if (slash == std::string::npos) continue;
      const std::string included = line.substr(prefix.size(), slash - prefix.size());
      ++includes;
      if (included == folder) continue;
      ASSERT_TRUE(FolderLevels().count(included)) << entry.path() << ": " << line;
      EXPECT_LT(FolderLevels().at(included), FolderLevels().at(folder))
          << entry.path() << " (" << folder << "/) includes " << included << "/: " << line;
    }
  }
  EXPECT_GT(files, 100);
  EXPECT_GT(includes, 300);
}

}  // namespace
}  // namespace penumbra
