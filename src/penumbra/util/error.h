#pragma once
// One error type for bad input: the message names the file and what is wrong with it.

#include <stdexcept>
#include <string>

namespace penumbra {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem) : std::runtime_error(file + ": " + problem) {}
};

}  // namespace penumbra
