#pragma once
// The errors a user can cause, each reported by the CLI as one "penumbra: error:" line
// (README, "Errors and exit status"):
//   InputError: a file is bad, missing or cannot be written (exit status 1);
//   UsageError: the command line asks for something impossible (exit status 2, as for
//   the options that CLI11 cannot parse).

#include <stdexcept>
#include <string>

namespace penumbra {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem) : std::runtime_error(file + ": " + problem) {}
};

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace penumbra
