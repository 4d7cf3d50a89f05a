#pragma once

#include <string>

namespace choreo::cli {

// choreo's version and git commit, and the versions of the libraries it links.
std::string VersionText();

}  // namespace choreo::cli
