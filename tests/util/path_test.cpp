// File-name extensions (src/penumbra/util/path.h): lower case, dot included, "" for none.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "penumbra/util/path.h"

namespace penumbra {
namespace {

TEST(LowercaseExtension, LowersTheLastExtension) {
  EXPECT_EQ(LowercaseExtension("scene.gltf"), ".gltf");
  EXPECT_EQ(LowercaseExtension("Scene.GLB"), ".glb");
  EXPECT_EQ(LowercaseExtension("out/Image.Png"), ".png");
  EXPECT_EQ(LowercaseExtension("frames.tar.EXR"), ".exr");
  EXPECT_EQ(LowercaseExtension(std::filesystem::path("a.b/c.JSON")), ".json");
  EXPECT_EQ(LowercaseExtension(std::string("mesh.OBJ")), ".obj");
}

TEST(LowercaseExtension, EmptyWhereThereIsNone) {
  EXPECT_EQ(LowercaseExtension(""), "");
  EXPECT_EQ(LowercaseExtension("README"), "");
  EXPECT_EQ(LowercaseExtension(".hidden"), "");     // a dot file's name, not an extension
  EXPECT_EQ(LowercaseExtension("dir.d/file"), "");  // the folder's dot does not count
  EXPECT_EQ(LowercaseExtension("file."), ".");
}

}  // namespace
}  // namespace penumbra
