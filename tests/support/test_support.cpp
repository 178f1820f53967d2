#include "test_support.h"
namespace penumbra::test {
std::string DataPath(const std::string& name) { return std::string(PENUMBRA_TEST_DATA) + "/" + name; }
}
