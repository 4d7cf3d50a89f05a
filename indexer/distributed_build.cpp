#include "indexer/distributed_build.h"

#include "core/communicator.h"

namespace choreo::indexer {

namespace {

void PutProblem(ByteWriter& out, const Problem& problem) {
  out.PutString(problem.subject);
  out.PutString(problem.what);
}

Problem GetProblem(ByteReader& in) {
  Problem problem;
  problem.subject = in.GetString();
  problem.what = in.GetString();
  return problem;
}

void PutMusic(ByteWriter& out, const MusicScan& scan) {
  out.Put(scan.ok);
  out.Put(scan.cached);
  out.PutString(scan.checksum);
  const audio::MusicFeatures& f = scan.features;
  out.Put(f.fps);
  out.Put(f.duration_seconds);
  out.Put(f.tempo_bpm);
  out.Put(f.frame_count);
  out.PutVector(f.frames);
  out.PutVector(f.beat_frames);
  PutProblem(out, scan.problem);
}

MusicScan GetMusic(ByteReader& in) {
  MusicScan scan;
  scan.ok = in.Get<bool>();
  scan.cached = in.Get<bool>();
  scan.checksum = in.GetString();
  audio::MusicFeatures& f = scan.features;
  f.fps = in.Get<double>();
  f.duration_seconds = in.Get<double>();
  f.tempo_bpm = in.Get<double>();
  f.frame_count = in.Get<int>();
  f.frames = in.GetVector<float>();
  f.beat_frames = in.GetVector<int>();
  scan.problem = GetProblem(in);
  return scan;
}

void PutMotion(ByteWriter& out, const MotionScan& scan) {
  out.Put(scan.ok);
  out.Put(scan.cached);
  out.PutString(scan.checksum);
  out.Put(scan.summary);
  PutProblem(out, scan.problem);
}

MotionScan GetMotion(ByteReader& in) {
  MotionScan scan;
  scan.ok = in.Get<bool>();
  scan.cached = in.Get<bool>();
  scan.checksum = in.GetString();
  scan.summary = in.Get<MotionSummary>();
  scan.problem = GetProblem(in);
  return scan;
}

}  // namespace

std::vector<int> AssignPassOneJobs(const Corpus& corpus, int ranks) {
  std::vector<std::string> paths;
  for (const MusicSource& m : corpus.music) paths.push_back(m.path);
  for (const TrackSource& t : corpus.tracks) paths.push_back(t.path);
  return AssignByFileSize(paths, ranks);
}

void ShareScans(const std::vector<int>& owner, std::vector<MusicScan>* music,
                std::vector<MotionScan>* motion) {
  Communicator& world = World();
  if (world.size() == 1) return;
  const std::size_t music_jobs = music->size();
  ByteWriter mine;
  for (std::size_t job = 0; job < owner.size(); ++job) {
    if (owner[job] != world.rank()) continue;
    if (job < music_jobs) {
      PutMusic(mine, (*music)[job]);
    } else {
      PutMotion(mine, (*motion)[job - music_jobs]);
    }
  }
  const std::vector<std::string> parts = world.AllGather(mine.bytes());
  for (int rank = 0; rank < world.size(); ++rank) {
    if (rank == world.rank()) continue;
    ByteReader in(parts[std::size_t(rank)]);
    for (std::size_t job = 0; job < owner.size(); ++job) {
      if (owner[job] != rank) continue;
      if (job < music_jobs) {
        (*music)[job] = GetMusic(in);
      } else {
        (*motion)[job - music_jobs] = GetMotion(in);
      }
    }
  }
}

int ShardOwner(int index) {
  return index % World().size();
}

void GatherShardRecords(std::vector<storage::ShardRecord>* records, int* shards_reused) {
  Communicator& world = World();
  if (world.size() == 1) return;
  ByteWriter mine;
  mine.Put(*shards_reused);
  for (std::size_t i = 0; i < records->size(); ++i) {
    if (ShardOwner(int(i)) != world.rank()) continue;
    const storage::ShardRecord& r = (*records)[i];
    mine.PutString(r.file);
    mine.Put(r.bytes);
    mine.PutString(r.checksum);
    for (int value : {r.first_track, r.track_count, r.first_segment, r.segment_count}) {
      mine.Put(value);
    }
    mine.Put(r.frames);
  }
  const std::vector<std::string> parts = world.Gather(mine.bytes(), 0);
  if (world.rank() != 0) return;
  *shards_reused = 0;
  for (int rank = 0; rank < world.size(); ++rank) {
    ByteReader in(parts[std::size_t(rank)]);
    *shards_reused += in.Get<int>();
    for (std::size_t i = 0; i < records->size(); ++i) {
      if (ShardOwner(int(i)) != rank) continue;
      storage::ShardRecord& r = (*records)[i];
      r.file = in.GetString();
      r.bytes = in.Get<std::uint64_t>();
      r.checksum = in.GetString();
      for (int* value : {&r.first_track, &r.track_count, &r.first_segment, &r.segment_count}) {
        *value = in.Get<int>();
      }
      r.frames = in.Get<std::int64_t>();
    }
  }
}

}  // namespace choreo::indexer
