#pragma once
// Output names of a frame sequence (`penumbra render ... --frames K --output frame_%04d.exr`):
// a file name with one printf-style frame number, %d or %0Nd (N from 1 to 9), and %% for a
// literal percent sign. Frame f of the sequence is written to FramePath(pattern, f).

#include <string>

namespace penumbra {

// Whether 'path' asks for one file per frame (it has a '%').
bool IsFramePattern(const std::string& path);
// Throws std::invalid_argument unless 'pattern' has exactly one frame number and otherwise
// only %% escapes.
void CheckFramePattern(const std::string& pattern);
// The pattern with its frame number replaced by 'frame' (zero-padded to N digits for %0Nd).
std::string FramePath(const std::string& pattern, int frame);

}  // namespace penumbra
