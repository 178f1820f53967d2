#include "penumbra/temporal/frame_pattern.h"

#include <stdexcept>

namespace penumbra {

namespace {

// Walks the pattern: literal text goes to 'literal', the frame number (its width, 0 for %d)
// to 'number'. Returns how many frame numbers there were.
template <typename Literal, typename Number>
int Walk(const std::string& pattern, Literal&& literal, Number&& number) {
  int numbers = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      literal(pattern[i]);
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      literal('%');
      ++i;
      continue;
    }
    int width = 0;
    size_t j = i + 1;
    if (j + 1 < pattern.size() && pattern[j] == '0' && pattern[j + 1] >= '1' && pattern[j + 1] <= '9') {
      width = pattern[j + 1] - '0';
      j += 2;
    }
    if (j >= pattern.size() || pattern[j] != 'd')
      throw std::invalid_argument("the output pattern '" + pattern +
                                  "' may hold only %d or %0Nd (N from 1 to 9) for the frame number, and %% for '%'");
    number(width);
    ++numbers;
    i = j;
  }
  return numbers;
}

}  // namespace

bool IsFramePattern(const std::string& path) { return path.find('%') != std::string::npos; }

void CheckFramePattern(const std::string& pattern) {
  const int numbers = Walk(
      pattern, [](char) {}, [](int) {});
  if (numbers != 1)
    throw std::invalid_argument("the output pattern '" + pattern + "' must hold exactly one frame number (%d or %0Nd)");
}

std::string FramePath(const std::string& pattern, int frame) {
  CheckFramePattern(pattern);
  std::string path;
  Walk(
      pattern, [&](char c) { path += c; },
      [&](int width) {
        std::string digits = std::to_string(frame);
        if (int(digits.size()) < width) digits.insert(0, size_t(width) - digits.size(), '0');
        path += digits;
      });
  return path;
}

}  // namespace penumbra
