#include "penumbra/util/path.h"

#include <cctype>

namespace penumbra {

std::string LowercaseExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

}  // namespace penumbra
