// The AIST++ corpus layout (docs/indexer.md), the one place its names and lists are read:
//   CORPUS/motions/<sequence>.pkl   sequences named like gBR_sBM_cAll_d04_mBR0_ch01: genre,
//                                   situation, camera, dancer, music id, choreography
//   CORPUS/music/<music id>.wav     the music ids are m<genre: 2 capitals><digit> (mBR0 .. mWA5)
//   CORPUS/ignore_list.txt          sequences with broken motion, one per line (optional)
//   CORPUS/splits/crossmodal_{train,val,test}.txt   the cross-modal splits, by music
#pragma once

#include <optional>
#include <set>
#include <string>

namespace choreo::storage::aist {

inline constexpr const char* kMotionsFolder = "motions";
inline constexpr const char* kMusicFolder = "music";
inline constexpr const char* kIgnoreListFile = "ignore_list.txt";

// Whether `id` is an AIST++ music id: m, two capitals (the genre), one digit.
bool IsMusicId(const std::string& id);
// The music id of a sequence name: its 5th '_'-separated field when that is a music id
// (gBR_sBM_cAll_d04_mBR0_ch01 -> mBR0); "" otherwise.
std::string MusicId(const std::string& sequence_name);
// The genre of a music id (mBR0 -> BR).
std::string MusicGenre(const std::string& music_id);

// The dance genre and situation of a sequence: its 1st and 2nd '_'-separated fields
// (gBR_sBM_cAll_d04_mBR0_ch01 -> gBR, sBM; sBM is basic, sFM free). Nothing unless the name
// has both in AIST++'s form (g or s, then two capitals).
struct SequenceStyle {
  std::string genre;      // "gBR"
  std::string situation;  // "sBM"
};
std::optional<SequenceStyle> SequenceStyleOf(const std::string& sequence_name);

// The start BPM FACT/AIST++ gave librosa's beat tracker (--aist-tempo-hints), from the music id
// (REFERENCE.md section 5): digit * 10 + 80, or digit * 5 + 110 for house (mHO); nothing when
// `music_id` is not a music id.
std::optional<double> StartBpm(const std::string& music_id);

// CORPUS/splits/crossmodal_<split>.txt (split: train, val or test).
std::string SplitFile(const std::string& corpus, const std::string& split);

// The names a list file holds, one per line: surrounding blanks trimmed, blank lines and
// # comments skipped. Throws Error as storage::ReadFile does.
std::set<std::string> ReadNameList(const std::string& path);
// The sequences of CORPUS/ignore_list.txt; empty when the corpus has none.
std::set<std::string> ReadIgnoreList(const std::string& corpus);

}  // namespace choreo::storage::aist
