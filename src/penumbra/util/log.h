#pragma once
// Messages for the user on stderr. Quiet mode silences Info, never warnings.

#include <string>

namespace penumbra {

void SetQuiet(bool quiet);
bool IsQuiet();
void Info(const std::string& message);
void Warn(const std::string& message);

}  // namespace penumbra
