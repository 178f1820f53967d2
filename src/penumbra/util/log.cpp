#include "penumbra/util/log.h"

#include <atomic>
#include <cstdio>

namespace penumbra {

namespace {
std::atomic<bool> quietMode{false};
}

void SetQuiet(bool quiet) { quietMode = quiet; }
bool IsQuiet() { return quietMode; }
void Info(const std::string& message) {
  if (!quietMode) std::fprintf(stderr, "%s\n", message.c_str());
}
void Warn(const std::string& message) { std::fprintf(stderr, "warning: %s\n", message.c_str()); }

}  // namespace penumbra
