#pragma once
// Strict number parsing for what a user types: the whole text must be the number, in range
// for its type, and finite. No wrap-around (4294967312 is not 16), no negative unsigned
// values (-1 is not 2^64-1), no rounding of "1e23" into an integer, no "nan" or "inf".

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <type_traits>

namespace penumbra {

// A decimal integer of type T ("-3", "+7"; not "3.0", "1e3", "0x10", " 5"), or nothing.
template <typename T>
std::optional<T> ParseInteger(std::string_view text) {
  static_assert(std::is_integral_v<T>);
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  if (text.empty() || text[0] == '+' || (std::is_unsigned_v<T> && text[0] == '-')) return std::nullopt;
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// A finite decimal number ("0.5", "-2", "1e-3"), or nothing (also for "nan", "inf" and
// values beyond the range of double).
inline std::optional<double> ParseFiniteNumber(std::string_view text) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  if (text.empty() || text[0] == '+') return std::nullopt;
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace penumbra
