// Which music a motion of an evaluation set is scored against for BeatAlign (docs/eval.md,
// "Music"), and that music's beats by choreo's beat tracker.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/progress.h"
#include "eval/motion_set.h"
#include "eval/seam_junctions.h"

namespace choreo::eval {

// The audio file a motion's beats come from: the song its provenance names (Error(kNotFound) when
// that file is missing), else music_dir/<AIST++ music id (storage::aist::MusicId)>.<ext>, else
// music_dir/<stem>.<ext>; "" when none exists. Database tracks use the beats stored in the
// database: "".
std::string MatchMusic(const MotionEntry& entry, const DanceProvenance* provenance,
                       const std::string& music_dir);

// Beat frames (60 fps) of every song, analysed in parallel (storage::AnalyzeAudioFile). Errors
// name the file.
std::map<std::string, std::vector<int>> BeatsOfSongs(const std::vector<std::string>& songs,
                                                     ProgressSink& progress);

}  // namespace choreo::eval
