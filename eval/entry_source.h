// The metrics' motion source (core/metrics/evaluation.h) over evaluation-set entries: loads a
// motion file or a database track on demand, runs forward kinematics, and attaches its music
// beats (a database track's stored beats, else the beats of its matched song) and the junctions
// its provenance gives.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/metrics/evaluation.h"
#include "eval/motion_set.h"
#include "eval/seam_junctions.h"

namespace choreo::eval {

class EntrySource final : public metrics::MotionSource {
 public:
  // `provenance` is parallel to `entries` (ignored for entries without a provenance file);
  // `beats` holds every matched song (BeatsOfSongs).
  EntrySource(std::vector<MotionEntry> entries, std::vector<DanceProvenance> provenance,
              std::map<std::string, std::vector<int>> beats);

  int size() const override { return int(entries_.size()); }
  const MotionEntry& entry(int i) const { return entries_[std::size_t(i)]; }
  // Thread-safe. Error(kInvalidInput) for an empty motion, naming it.
  metrics::EvaluationMotion Load(int i) const override;

 private:
  std::vector<MotionEntry> entries_;
  std::vector<DanceProvenance> provenance_;
  std::map<std::string, std::vector<int>> beats_;
};

}  // namespace choreo::eval
