// Pass 2 for one track: read its motion again (pass 1 kept only its length), trim it to the
// aligned length, label its frames from its music's labels, cut it at the beats, and compute the
// label histograms, the track PDF and the FK joint positions a shard stores.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "storage/shard_writer.h"

namespace choreo::indexer {

struct PlannedTrack {
  std::string name;
  std::string path;        // motion file to read
  std::string display;     // stored as the track's source
  std::string checksum;    // of the motion file in pass 1
  int index = 0;           // global track index
  int music = 0;           // index into the database's music list
  int frame_count = 0;     // aligned length
  std::vector<int> beats;  // inside [0, frame_count)
  int first_segment = 0;   // global index of its first segment
  int segment_count() const { return beats.size() < 2 ? 0 : int(beats.size()) - 1; }
};

// Builds the shard content of one track. `music_labels` are the codebook labels of its music,
// at least frame_count of them. Throws Error naming the motion file if it changed since pass 1.
storage::ShardTrack BuildShardTrack(const PlannedTrack& track,
                                    const std::vector<std::uint16_t>& music_labels, int clusters,
                                    double pdf_epsilon, double fps);

}  // namespace choreo::indexer
