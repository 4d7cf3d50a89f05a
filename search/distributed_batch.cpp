#include "search/distributed_batch.h"

#include <algorithm>
#include <cstdint>

#include "core/communicator.h"
#include "storage/audio_file.h"

namespace choreo::search {
namespace {

// Songs go out by their samples (frames x channels, from the header): decoding, resampling and
// analysing a song grow with them, and the file size does not tell them (FLAC packs 2-3x more
// per byte than WAV: by size, two ranks on 55 mixed real songs ended 0.6 s apart, docs/scale.md).
std::vector<int> OwnerOfJobs(const std::vector<BatchJob>& jobs) {
  std::vector<std::uint64_t> samples;
  for (const BatchJob& job : jobs) samples.push_back(storage::AudioSamples(job.song));
  return AssignByCost(samples, World().size());
}

void PutOutcome(ByteWriter& out, const SongOutcome& s) {
  out.PutString(s.song);
  out.PutString(s.output);
  out.Put(s.status);
  out.PutString(s.error);
  out.Put(s.frames);
  out.Put(s.beat_intervals);
  out.Put(s.timings);
}

SongOutcome GetOutcome(ByteReader& in) {
  SongOutcome s;
  s.song = in.GetString();
  s.output = in.GetString();
  s.status = in.Get<SongOutcome::Status>();
  s.error = in.GetString();
  s.frames = in.Get<int>();
  s.beat_intervals = in.Get<int>();
  s.timings = in.Get<PhaseTimings>();
  return s;
}

}  // namespace

std::vector<BatchJob> JobsOfThisRank(const std::vector<BatchJob>& jobs) {
  if (World().size() == 1) return jobs;
  const std::vector<int> owner = OwnerOfJobs(jobs);
  std::vector<BatchJob> mine;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (owner[i] == World().rank()) mine.push_back(jobs[i]);
  }
  return mine;
}

void GatherBatchSummary(const std::vector<BatchJob>& jobs, BatchSummary* summary) {
  Communicator& world = World();
  if (world.size() == 1) return;
  ByteWriter mine;
  mine.Put(summary->wall_seconds);
  for (const SongOutcome& s : summary->songs) PutOutcome(mine, s);
  const std::vector<std::string> parts = world.Gather(mine.bytes(), 0);
  if (world.rank() != 0) return;
  const std::vector<int> owner = OwnerOfJobs(jobs);
  BatchSummary whole;
  whole.songs.resize(jobs.size());
  for (int rank = 0; rank < world.size(); ++rank) {
    ByteReader in(parts[std::size_t(rank)]);
    whole.wall_seconds = std::max(whole.wall_seconds, in.Get<double>());
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (owner[i] == rank) whole.songs[i] = GetOutcome(in);
    }
  }
  for (const SongOutcome& s : whole.songs) {
    whole.generated += s.status == SongOutcome::Status::kGenerated;
    whole.skipped += s.status == SongOutcome::Status::kSkipped;
    whole.failed += s.status == SongOutcome::Status::kFailed;
  }
  *summary = std::move(whole);
}

}  // namespace choreo::search
