#pragma once
/// rwpsim sub-commands. Each returns the process exit code (0 ok, 2 usage error, 1 failure).

#include <string>
#include <vector>

namespace rwpsim {

using Args = std::vector<std::string>;

int cmdDesign(const Args& args);

} // namespace rwpsim
