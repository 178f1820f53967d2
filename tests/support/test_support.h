#pragma once
// Helpers shared by the test files.

#include <filesystem>
#include <string>
#include <vector>

#include "penumbra/image/image.h"

namespace penumbra::test {

// True in a build under AddressSanitizer (-DPENUMBRA_SANITIZE=ON, docs/sanitizers.md). Its
// shadow memory reserves terabytes of address space at start-up, so a limit on the address
// space (RLIMIT_AS, `ulimit -v`) stops an instrumented program before main.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

// Path of a file under tests/data.
std::string DataPath(const std::string& name);

// A w x h RGB image of one colour.
Image Constant(int w, int h, Vec3f colour);

// The whole content of a file ("" if it cannot be read).
std::string ReadAll(const std::filesystem::path& path);

// s in single quotes for /bin/sh.
std::string ShellQuote(const std::string& s);

// What one run of the penumbra CLI did.
struct CliResult {
  bool exited = false;  // false: killed by a signal
  int status = -1;
  std::string out, err;
  std::vector<std::string> errLines;  // the non-empty lines of err
};

// Runs PENUMBRA_CLI with 'args' in folder 'workDir', its stdout and stderr going through
// files in 'logDir', killed after 'timeLimitSeconds' (a hang fails the test rather than the
// suite). 'shellSetup' runs in the same /bin/sh first (e.g. "ulimit -f 0").
CliResult RunCli(const std::filesystem::path& workDir, const std::vector<std::string>& args,
                 const std::filesystem::path& logDir, const std::string& shellSetup = "", int timeLimitSeconds = 300);

}  // namespace penumbra::test
