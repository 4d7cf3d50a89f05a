#include "indexer/tempo_hints.h"

#include <cctype>

namespace choreo::indexer {

std::optional<double> AistStartBpm(const std::string& music_id) {
  if (music_id.size() != 4 || music_id[0] != 'm' ||
      !std::isdigit(static_cast<unsigned char>(music_id[3]))) {
    return std::nullopt;
  }
  const int digit = music_id[3] - '0';
  if (music_id.compare(1, 2, "HO") == 0) return digit * 5 + 110.0;
  return digit * 10 + 80.0;
}

}  // namespace choreo::indexer
