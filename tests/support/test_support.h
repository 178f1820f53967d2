#pragma once
#include <string>
namespace penumbra::test {
// Path of a file under tests/data.
std::string DataPath(const std::string& name);
}
