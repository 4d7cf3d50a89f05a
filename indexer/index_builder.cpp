#include "indexer/index_builder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/partitioner.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "choreo/build_info.h"
#include "core/communicator.h"
#include "core/error.h"
#include "core/log.h"
#include "core/util/timing.h"
#include "indexer/build_cache.h"
#include "indexer/distributed_build.h"
#include "indexer/output_folder.h"
#include "indexer/segments.h"
#include "indexer/source_scan.h"
#include "indexer/track_builder.h"
#include "storage/aist_layout.h"
#include "storage/checksum.h"
#include "storage/database_schema.h"
#include "storage/shard_writer.h"

namespace choreo::indexer {
namespace fs = std::filesystem;

namespace {

constexpr double kFps = storage::kDatabaseFps;

using util::Clock;
using util::ProcessCpuSeconds;
using util::Since;

void ValidateSettings(const IndexSettings& s) {
  Require(!s.output.empty(), ErrorKind::kUsage, "an output folder is required (-o DB)");
  Require(s.codebook.clusters >= 2 && s.codebook.clusters <= 65535, ErrorKind::kUsage,
          "--clusters must be in 2..65535");
  Require(s.codebook.pca_dim >= 1 && s.codebook.pca_dim <= audio::kMusicFeatureDim,
          ErrorKind::kUsage, "--pca must be in 1.." + std::to_string(audio::kMusicFeatureDim));
  Require(s.codebook.max_iterations >= 1, ErrorKind::kUsage, "--iterations must be at least 1");
  Require(s.pdf_epsilon > 0 && std::isfinite(s.pdf_epsilon), ErrorKind::kUsage,
          "the PDF epsilon must be positive");
  Require(s.shard_frames >= 1, ErrorKind::kUsage, "--shard-frames must be at least 1");
  Require(s.gzip_level >= 0 && s.gzip_level <= 9, ErrorKind::kUsage, "--gzip must be in 0..9");
}

// Throws under --strict when there is any problem.
void EnforceStrict(const IndexSettings& settings, const Problems& problems) {
  if (!settings.strict || problems.empty()) return;
  std::string message = std::to_string(problems.size()) + " problem" +
                        (problems.size() == 1 ? "" : "s") + " with the corpus (--strict):";
  for (const Problem& p : problems) message += "\n  " + p.ToString();
  throw Error(ErrorKind::kInvalidInput, message);
}

// What the manifest records of this build (fps, hop and the features are the defaults).
storage::DatabaseSettings DatabaseSettingsOf(const IndexSettings& s, const Corpus& corpus) {
  storage::DatabaseSettings d;
  d.choreo_version = CHOREO_VERSION_STRING;
  d.codebook = s.codebook;
  d.pdf_epsilon = s.pdf_epsilon;
  d.aist_tempo_hints = s.aist_tempo_hints;
  d.chroma_cqt = s.cqt;
  d.shard_frames = s.shard_frames;
  d.gzip_level = s.gzip_level;
  d.corpus = {corpus.layout, s.corpus.corpus, s.corpus.manifest, s.corpus.music_folder,
              s.corpus.split};
  return d;
}

audio::AnalysisSettings AnalysisFor(const MusicSource& music, const IndexSettings& settings) {
  audio::AnalysisSettings analysis;
  analysis.fps = kFps;
  analysis.source_name = music.display;
  analysis.cqt = settings.cqt;
  if (settings.aist_tempo_hints) {
    if (const auto bpm = storage::aist::StartBpm(music.id)) {
      analysis.start_bpm = *bpm;
    } else {
      log::Warn(music.display + ": --aist-tempo-hints: " + music.id +
                " is not an AIST++ music id; using the default start tempo");
    }
  }
  return analysis;
}

// One music piece that made it into the database.
struct IndexedMusic {
  int source = 0;  // index into Corpus::music
  const audio::MusicFeatures* features = nullptr;
  std::string checksum;
  std::vector<int> tracks;  // global track indices
  std::vector<std::uint16_t> labels;
};

struct ShardPlan {
  int index = 0;
  std::size_t first = 0, count = 0;  // range of planned tracks
  std::string build_key;
};

std::string BuildKey(const std::string& identity, const ShardPlan& plan,
                     const std::vector<PlannedTrack>& tracks) {
  storage::Xxh64 hash;
  const auto add = [&](const std::string& text) {
    hash.Update(text.data(), text.size());
    hash.Update("\n", 1);
  };
  add(identity);
  add("shard " + std::to_string(plan.index));
  for (std::size_t i = plan.first; i < plan.first + plan.count; ++i) {
    const PlannedTrack& t = tracks[i];
    add(t.name + "|" + t.display + "|" + t.checksum + "|" + std::to_string(t.index) + "|" +
        std::to_string(t.music) + "|" + std::to_string(t.frame_count) + "|" +
        std::to_string(t.first_segment));
    std::string beats;
    for (int b : t.beats) beats += std::to_string(b) + ",";
    add(beats);
  }
  char text[32];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash.Digest()));
  return text;
}

// Pass 1's results, in corpus order.
struct Scans {
  std::vector<MusicScan> music;    // one per distinct music file
  std::vector<MotionScan> motion;  // one per track
};

// Pass 1: this rank's distinct music files and motion files (`owner`), in parallel, longest jobs
// first; the other ranks' scans are left empty.
Scans ScanSources(const Corpus& corpus, const IndexSettings& settings, const BuildCache& cache,
                  const std::vector<int>& owner, ProgressSink& progress) {
  const std::size_t music_jobs = corpus.music.size();
  Scans scans{std::vector<MusicScan>(music_jobs), std::vector<MotionScan>(corpus.tracks.size())};
  std::vector<std::size_t> mine;
  for (std::size_t job = 0; job < owner.size(); ++job) {
    if (owner[job] == World().rank()) mine.push_back(job);
  }
  const std::size_t jobs = mine.size();
  std::atomic<std::size_t> done{0};
  progress.Begin("read & analyse", jobs);
  // One job per task (grain 1, simple partitioner): the long music analyses come first and the
  // threads share the rest as they free up.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, jobs, 1),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const std::size_t job = mine[i];
          if (job < music_jobs) {
            const MusicSource& music = corpus.music[job];
            scans.music[job] = ScanMusic(music, AnalysisFor(music, settings), cache);
          } else {
            scans.motion[job - music_jobs] =
                ScanMotion(corpus.tracks[job - music_jobs], kFps, cache);
          }
          progress.Advance(++done);
        }
      },
      tbb::simple_partitioner());
  progress.End();
  return scans;
}

// The problems of the scans this rank ran, music first.
Problems ProblemsOfScans(const Scans& scans) {
  Problems problems;
  for (const MusicScan& scan : scans.music) {
    if (!scan.ok && !scan.problem.subject.empty()) problems.push_back(scan.problem);
  }
  for (const MotionScan& scan : scans.motion) {
    if (!scan.ok && !scan.problem.subject.empty()) problems.push_back(scan.problem);
  }
  return problems;
}

// The tracks and music pieces that go into the database.
struct Selection {
  std::vector<PlannedTrack> tracks;
  std::vector<IndexedMusic> music;
};

// Aligns each scanned motion with its music (trimmed to the shorter) and keeps the tracks with
// two beats or more. Problems are appended in a fixed order (music first, then tracks), whatever
// the threads of pass 1 did.
Selection AlignTracks(const Corpus& corpus, const Scans& scans, IndexSummary* summary,
                      Problems* problems) {
  for (const MusicScan& scan : scans.music) {
    if (scan.ok) {
      ++(scan.cached ? summary->music_cached : summary->music_analysed);
    } else {
      problems->push_back(scan.problem);
    }
  }
  Selection selected;
  std::vector<int> music_map(scans.music.size(), -1);  // corpus music -> database music
  for (std::size_t i = 0; i < corpus.tracks.size(); ++i) {
    const TrackSource& source = corpus.tracks[i];
    const MotionScan& scan = scans.motion[i];
    if (!scan.ok) {
      problems->push_back(scan.problem);
      continue;
    }
    ++(scan.cached ? summary->motions_cached : summary->motions_read);
    const MusicScan& music_scan = scans.music[std::size_t(source.music)];
    const std::string& music_name = corpus.music[std::size_t(source.music)].display;
    if (!music_scan.ok) {
      problems->push_back(
          {source.display, "skipped: its music " + music_name + " could not be used"});
      continue;
    }
    const audio::MusicFeatures& features = music_scan.features;
    PlannedTrack t;
    t.name = source.name;
    t.path = source.path;
    t.display = source.display;
    t.checksum = scan.checksum;
    t.frame_count = std::min(scan.summary.frames, features.frame_count);
    if (std::abs(scan.summary.frames - features.frame_count) > kFps) {
      ++summary->trimmed;
      log::Warn(source.display + ": motion has " + std::to_string(scan.summary.frames) +
                " frames, its music " + music_name + " " + std::to_string(features.frame_count) +
                "; indexing the first " + std::to_string(t.frame_count) + " frames of both");
    }
    t.beats = BeatsInside(features.beat_frames, t.frame_count);
    if (t.beats.size() < 2) {
      problems->push_back({source.display, "fewer than two beats of its music fall within its " +
                                               std::to_string(t.frame_count) + " frames; skipped"});
      continue;
    }
    int& m = music_map[std::size_t(source.music)];
    if (m < 0) {
      m = int(selected.music.size());
      selected.music.push_back({source.music, &features, music_scan.checksum, {}, {}});
    }
    t.music = m;
    t.index = int(selected.tracks.size());
    selected.music[std::size_t(m)].tracks.push_back(t.index);
    selected.tracks.push_back(std::move(t));
  }
  return selected;
}

// The codebook, fitted on the frames of every indexed music piece in music order; then every
// piece's frames labelled with it.
stats::Codebook FitCodebookAndLabel(const IndexSettings& settings, std::vector<IndexedMusic>* music,
                                    stats::CodebookFitReport* fit) {
  std::vector<float> all_frames;
  for (const IndexedMusic& m : *music) {
    all_frames.insert(all_frames.end(), m.features->frames.begin(), m.features->frames.end());
  }
  const std::size_t frame_total = all_frames.size() / audio::kMusicFeatureDim;
  Require(frame_total >= std::size_t(settings.codebook.clusters), ErrorKind::kInvalidInput,
          "the corpus has " + std::to_string(frame_total) + " music frames, too few for " +
              std::to_string(settings.codebook.clusters) + " clusters (lower --clusters)");
  const stats::Codebook codebook = stats::FitCodebook(
      all_frames.data(), frame_total, audio::kMusicFeatureDim, settings.codebook, fit);
  all_frames = {};
  RankPhase phase("cb label");
  tbb::parallel_for(std::size_t{0}, music->size(), [&](std::size_t i) {
    IndexedMusic& m = (*music)[i];
    m.labels.resize(std::size_t(m.features->frame_count));
    stats::LabelFrames(codebook, m.features->frames.data(), m.labels.size(), m.labels.data());
  });
  return codebook;
}

// The manifest's music table: each piece's id, source, length, tempo and label PDF.
std::vector<storage::MusicRecord> MusicTable(const Corpus& corpus,
                                             const std::vector<IndexedMusic>& music, int clusters,
                                             double pdf_epsilon) {
  std::vector<storage::MusicRecord> table;
  for (const IndexedMusic& m : music) {
    const MusicSource& source = corpus.music[std::size_t(m.source)];
    storage::MusicRecord record;
    record.id = source.id;
    record.genre = source.genre;
    record.source = source.display;
    record.frame_count = m.features->frame_count;
    record.tempo_bpm = m.features->tempo_bpm;
    record.pdf = stats::LabelPdf(m.labels.data(), m.labels.size(), clusters, pdf_epsilon);
    record.tracks = m.tracks;
    table.push_back(std::move(record));
  }
  return table;
}

// What every shard's build key starts from: the schema, the settings, the codebook and the
// music files' contents. A finished shard is kept only when all of them are unchanged.
std::string BuildIdentity(const storage::ManifestContent& manifest, const Corpus& corpus,
                          const std::vector<IndexedMusic>& music) {
  std::string identity = "choreo-dance-database schema " +
                         std::to_string(storage::kDatabaseSchemaVersion) + "\n" +
                         storage::DatabaseSettingsJson(manifest.settings).dump() + "\n";
  storage::Xxh64 hash;
  const stats::Codebook& codebook = manifest.codebook;
  for (const std::vector<float>* v : {&codebook.feature_mean, &codebook.feature_scale,
                                      &codebook.components, &codebook.centroids}) {
    hash.Update(v->data(), v->size() * sizeof(float));
  }
  identity += "codebook " + std::to_string(hash.Digest()) + "\n";
  for (const IndexedMusic& m : music) {
    identity += corpus.music[std::size_t(m.source)].id + "|" + m.checksum + "\n";
  }
  return identity;
}

// Numbers the segments of every track and cuts the tracks, in order, into shards of about
// `shard_frames` frames (at least one track each), each with its build key. Returns the shards;
// `*segments` is the total number of segments.
std::vector<ShardPlan> PlanShards(const std::string& identity, std::int64_t shard_frames,
                                  std::vector<PlannedTrack>* planned, int* segments) {
  int segment = 0;
  std::vector<ShardPlan> shards;
  std::int64_t frames = 0;
  for (std::size_t i = 0; i < planned->size(); ++i) {
    PlannedTrack& t = (*planned)[i];
    t.first_segment = segment;
    segment += t.segment_count();
    if (shards.empty() || (frames + t.frame_count > shard_frames && shards.back().count > 0)) {
      shards.push_back({int(shards.size()), i, 0, {}});
      frames = 0;
    }
    ++shards.back().count;
    frames += t.frame_count;
  }
  for (ShardPlan& plan : shards) plan.build_key = BuildKey(identity, plan, *planned);
  *segments = segment;
  return shards;
}

// Pass 2: shards in order through a pipeline (a finished shard with the same build key is
// kept); the tracks of a shard in parallel; one writer. Fills manifest->shards.
void WriteShards(const IndexSettings& settings, const std::vector<ShardPlan>& shards,
                 const Selection& selected, storage::ManifestContent* manifest,
                 IndexSummary* summary, ProgressSink& progress) {
  const int k = manifest->codebook.clusters;
  manifest->shards.resize(shards.size());
  std::atomic<std::size_t> tracks_done{0};
  progress.Begin("write shards", selected.tracks.size());
  struct Work {
    const ShardPlan* plan = nullptr;
    std::optional<storage::ShardRecord> finished;
    storage::ShardContent content;
  };
  std::vector<Work> work_items(shards.size());
  std::size_t next = 0;
  const auto read_plan = [&](tbb::flow_control& fc) -> Work* {
    if (next == shards.size()) {
      fc.stop();
      return nullptr;
    }
    Work* work = &work_items[next];
    work->plan = &shards[next++];
    return work;
  };
  const auto build_shard = [&](Work* work) {
    const ShardPlan& plan = *work->plan;
    if (ShardOwner(plan.index) != World().rank()) return work;  // another rank's
    work->finished = storage::FinishedShard(settings.output, plan.index, plan.build_key);
    if (work->finished) return work;
    storage::ShardContent& c = work->content;
    const PlannedTrack& first = selected.tracks[plan.first];
    c.index = plan.index;
    c.first_track = first.index;
    c.first_segment = first.first_segment;
    c.clusters = k;
    c.fps = kFps;
    c.build_key = plan.build_key;
    c.tracks.resize(plan.count);
    tbb::parallel_for(std::size_t{0}, plan.count, [&](std::size_t i) {
      const PlannedTrack& t = selected.tracks[plan.first + i];
      c.tracks[i] = BuildShardTrack(t, selected.music[std::size_t(t.music)].labels, k,
                                    settings.pdf_epsilon, kFps);
    });
    return work;
  };
  storage::ShardWriteOptions write_options;
  write_options.gzip_level = settings.gzip_level;
  const auto write_shard = [&](Work* work) {
    const ShardPlan& plan = *work->plan;
    if (ShardOwner(plan.index) != World().rank()) {
      // another rank's
    } else if (work->finished) {
      manifest->shards[std::size_t(plan.index)] = *work->finished;
      ++summary->shards_reused;
    } else {
      manifest->shards[std::size_t(plan.index)] =
          storage::WriteShard(settings.output, work->content, write_options);
      work->content = {};  // the frames are on disk: free them
    }
    progress.Advance(tracks_done += plan.count);
  };
  tbb::parallel_pipeline(
      2, tbb::make_filter<void, Work*>(tbb::filter_mode::serial_in_order, read_plan) &
             tbb::make_filter<Work*, Work*>(tbb::filter_mode::parallel, build_shard) &
             tbb::make_filter<Work*, void>(tbb::filter_mode::serial_in_order, write_shard));
  progress.End();
}

// Discovers the corpus; throws when there is nothing to index (or a problem under --strict).
Corpus Discover(const IndexSettings& settings) {
  Corpus corpus = DiscoverCorpus(settings.corpus);
  EnforceStrict(settings, corpus.problems);
  const Problems& problems = corpus.problems;
  Require(!corpus.tracks.empty(), ErrorKind::kInvalidInput,
          "nothing to index in " +
              (corpus.layout == "manifest" ? settings.corpus.manifest : settings.corpus.corpus) +
              (problems.empty() ? std::string()
                                : " (" + std::to_string(problems.size()) +
                                      " problems, first: " + problems[0].ToString() + ")"));
  return corpus;
}

// One build, phase by phase: discovery, pass 1 (scan and align every source), the codebook, pass 2
// (plan and write the shards, then the manifest). Every rank runs every phase.
class DatabaseBuild {
 public:
  DatabaseBuild(const IndexSettings& settings, ProgressSink& progress)
      : settings_(settings), progress_(progress) {}

  IndexSummary Run() {
    const Corpus corpus = DiscoverAndLock();
    Selection selected = PassOne(corpus);
    storage::ManifestContent manifest = FitCodebook(corpus, &selected);
    const int shards = PassTwo(corpus, &selected, &manifest);
    summary_.tracks = int(selected.tracks.size());
    summary_.music = int(selected.music.size());
    summary_.shards = shards;
    for (const storage::ShardRecord& s : manifest.shards) {
      summary_.frames += s.frames;
      summary_.database_bytes += s.bytes;
    }
    if (World().rank() == 0) {
      summary_.database_bytes +=
          fs::file_size(fs::path(settings_.output) / storage::schema::kManifestFile);
    }
    summary_.motion_hours = double(summary_.frames) / kFps / 3600.0;
    summary_.problems = std::move(problems_);
    return std::move(summary_);
  }

 private:
  // Discovery, before anything is written; then rank 0 alone locks the folder and clears
  // leftovers, before any rank writes to it.
  Corpus DiscoverAndLock() {
    Corpus corpus = Discover(settings_);
    summary_.layout = corpus.layout;
    summary_.ignored = corpus.ignored;
    summary_.outside_split = corpus.outside_split;
    problems_ = corpus.problems;
    if (World().rank() == 0) output_.emplace(settings_.output);
    World().Barrier();
    return corpus;
  }

  Selection PassOne(const Corpus& corpus) {
    const BuildCache cache(OutputFolder::CacheFolderOf(settings_.output), settings_.use_cache);
    const std::vector<int> owner = AssignPassOneJobs(corpus, World().size());
    phase_.Next("pass 1 scan");
    scans_ = ScanSources(corpus, settings_, cache, owner, progress_);
    phase_.Next("pass 1 share");
    if (World().size() > 1) EnforceStrict(settings_, ProblemsOfScans(scans_));  // names this rank
    ShareScans(owner, &scans_.music, &scans_.motion);
    phase_.Next("align");
    Selection selected = AlignTracks(corpus, scans_, &summary_, &problems_);
    EnforceStrict(settings_, problems_);
    Require(
        !selected.tracks.empty(), ErrorKind::kInvalidInput,
        "nothing could be indexed: every track had a problem (" + std::to_string(problems_.size()) +
            ", first: " + (problems_.empty() ? std::string("?") : problems_[0].ToString()) + ")");
    summary_.pass1_seconds = Since(start_);
    summary_.pass1_cpu = ProcessCpuSeconds() - start_cpu_;
    return selected;
  }

  storage::ManifestContent FitCodebook(const Corpus& corpus, Selection* selected) {
    const Clock::time_point codebook_start = Clock::now();
    const double codebook_cpu = ProcessCpuSeconds();
    phase_.Next("codebook");
    progress_.Begin("fit codebook", 1);
    storage::ManifestContent manifest;
    manifest.settings = DatabaseSettingsOf(settings_, corpus);
    manifest.codebook = FitCodebookAndLabel(settings_, &selected->music, &summary_.fit);
    progress_.Advance(1);
    progress_.End();
    summary_.codebook_seconds = Since(codebook_start);
    summary_.codebook_cpu = ProcessCpuSeconds() - codebook_cpu;
    return manifest;
  }

  // The music table and the shard plan (segment numbering is known from the beats), the shards,
  // the manifest. Returns the number of shards.
  int PassTwo(const Corpus& corpus, Selection* selected, storage::ManifestContent* manifest) {
    phase_.Next("plan");
    manifest->music =
        MusicTable(corpus, selected->music, manifest->codebook.clusters, settings_.pdf_epsilon);
    const std::vector<ShardPlan> shards =
        PlanShards(BuildIdentity(*manifest, corpus, selected->music), settings_.shard_frames,
                   &selected->tracks, &summary_.segments);
    const Clock::time_point pass2_start = Clock::now();
    const double pass2_cpu = ProcessCpuSeconds();
    if (output_) {
      output_->RemoveManifest();
      output_->RemoveShardsFrom(int(shards.size()));
    }
    World().Barrier();
    phase_.Next("pass 2 write");
    WriteShards(settings_, shards, *selected, manifest, &summary_, progress_);
    phase_.Next("pass 2 gather");
    GatherShardRecords(&manifest->shards, &summary_.shards_reused);
    if (World().rank() == 0) storage::WriteManifest(settings_.output, *manifest);
    summary_.pass2_seconds = Since(pass2_start);
    summary_.pass2_cpu = ProcessCpuSeconds() - pass2_cpu;
    return int(shards.size());
  }

  const IndexSettings& settings_;
  ProgressSink& progress_;
  const Clock::time_point start_ = Clock::now();
  const double start_cpu_ = ProcessCpuSeconds();
  IndexSummary summary_;
  Problems problems_;
  RankPhase phase_{"discover"};
  std::optional<OutputFolder> output_;
  Scans scans_;  // pass 1's results, which the selection's music points into  // rank 0's lock on
                 // the folder, for the whole build
};

}  // namespace

IndexSummary BuildDatabase(const IndexSettings& settings, ProgressSink& progress) {
  ValidateSettings(settings);
  return DatabaseBuild(settings, progress).Run();
}

}  // namespace choreo::indexer
