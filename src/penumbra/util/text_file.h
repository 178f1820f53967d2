#pragma once
// Text output that never leaves a partial file: written to a temporary name, then renamed.

#include <string>

namespace penumbra {

// Throws InputError(path, ...) when the file cannot be written.
void WriteTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace penumbra
