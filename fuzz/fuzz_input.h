#pragma once
// Shared by the fuzz targets (docs/fuzzing.md). The loaders read files by name, and a scene
// file names others relative to its own folder (a glTF its buffers and images, an OBJ its
// mtllib, a JSON scene its mesh), so each input libFuzzer makes is written to a file in a
// folder of this process's own and loaded from there, through the public loader.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "penumbra/util/error.h"

namespace penumbra::fuzz {

// This process's folder, <tmp>/penumbra-fuzz-<pid>, created on first use.
inline const std::filesystem::path& Folder() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path f = std::filesystem::temp_directory_path() / ("penumbra-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

// Writes 'size' bytes to Folder()/name and returns its path.
inline std::string WriteFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (Folder() / name).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();  // the fuzzer itself cannot work: stop rather than report false results
  }
  return path;
}

// Loads the input as the file Folder()/name. An InputError is what bad input should give;
// any other exception escapes, and libFuzzer reports it as a crash.
template <typename Load>
int LoadInput(const std::string& name, const uint8_t* data, size_t size, Load load) {
  const std::string path = WriteFile(name, data, size);
  try {
    load(path);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace penumbra::fuzz
