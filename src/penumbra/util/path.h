#pragma once
// File names: what a file's extension says of its type, whatever the case of its name.

#include <filesystem>
#include <string>

namespace penumbra {

// The extension of the file name, dot included, in lower case: "Scene.GLB" -> ".glb",
// "a/image.tar.PNG" -> ".png"; "" where there is none ("README", ".hidden").
std::string LowercaseExtension(const std::filesystem::path& path);

}  // namespace penumbra
