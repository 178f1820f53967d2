#include "penumbra/util/text_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "penumbra/util/error.h"

namespace penumbra {

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp);
    out << text;
    if (!out) {
      std::remove(temp.c_str());
      throw InputError(path, "cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw InputError(path, "cannot write: " + ec.message());
  }
}

}  // namespace penumbra
