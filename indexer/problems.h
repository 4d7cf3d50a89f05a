// Problems with corpus input (a motion without music, a corrupt file, ...): each names the file
// or manifest line. A build reports them all and indexes the rest; `--strict` makes any fatal.
#pragma once

#include <string>
#include <vector>

namespace choreo::indexer {

struct Problem {
  std::string subject;  // the file, or "manifest.csv:12"
  std::string what;     // what is wrong, and what was skipped because of it

  std::string ToString() const { return subject + ": " + what; }
};

using Problems = std::vector<Problem>;

}  // namespace choreo::indexer
