// --aist-tempo-hints: the start BPM FACT/AIST++ gave librosa's beat tracker, derived from the
// music id (REFERENCE.md section 5): int(id[3]) * 10 + 80, or * 5 + 110 for house (mHO).
#pragma once

#include <optional>
#include <string>

namespace choreo::indexer {

// The hinted start BPM of an AIST++ music id such as "mBR0" (80) or "mHO3" (125); nothing when
// the id is not of the form m<2 letters><digit>.
std::optional<double> AistStartBpm(const std::string& music_id);

}  // namespace choreo::indexer
