#include "bench/quality/quality_suite.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "bench/quality/motion_measures.h"
#include "bench/quality/shared_folder.h"
#include "core/error.h"
#include "core/metrics/evaluation.h"
#include "core/motion/forward_kinematics.h"
#include "core/util/random.h"
#include "core/util/timing.h"
#include "eval/entry_source.h"
#include "eval/music_match.h"
#include "eval/seam_junctions.h"
#include "indexer/corpus.h"
#include "indexer/index_builder.h"
#include "search/generator.h"
#include "search/provenance.h"
#include "storage/audio_file.h"
#include "storage/motion_io.h"
#include "synth/corpus_writer.h"

namespace choreo::bench {
namespace {
namespace fs = std::filesystem;
using metrics::EvaluationMotion;
using util::Clock;
using util::Since;

constexpr int kControlBlockFrames = 30;  // the control's shuffled blocks: half a second at 60 fps

bool IsDirectory(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

// ---------------------------------------------------------------------------------------------
// The database and the corpus whose test split is held out.

struct Data {
  std::string database, corpus, music;
};

// The AIST++-sized synthetic corpus (`choreo synth --songs 60 --dances-per-song 23
// --seconds 13 --seed 7`), its train split indexed (`choreo index C -o DB --split train`).
Data BuildSyntheticData(const QualitySettings& s, ProgressSink& progress) {
  const fs::path work = fs::path(s.workdir) / "quality";
  synth::SyntheticCorpusSettings corpus;
  corpus.plan.songs = s.quick ? 6 : 60;
  corpus.plan.dances_per_song = s.quick ? 6 : 23;
  corpus.plan.seconds = s.quick ? 8.0 : 13.0;
  corpus.plan.seed = 7;
  corpus.replace_other_settings = true;  // the work folder is the suite's own (--quick or not)
  synth::WriteSyntheticCorpus((work / "corpus").string(), corpus, progress);
  indexer::IndexSettings index;
  index.corpus.corpus = (work / "corpus").string();
  index.corpus.split = "train";
  index.output = (work / "db").string();
  fs::remove_all(index.output);  // a database of other settings would be finished, not rebuilt
  indexer::BuildDatabase(index, progress);
  return {index.output, index.corpus.corpus, (work / "corpus" / "music").string()};
}

// --db DB: its corpus is --corpus, else the folder its manifest names.
Data GivenData(const QualitySettings& s, const storage::DatabaseIndex& db) {
  Data data{s.database, s.corpus, ""};
  if (!s.corpus.empty()) {
    Require(IsDirectory(s.corpus), ErrorKind::kNotFound, s.corpus + ": no such folder (--corpus)");
  } else {
    data.corpus = db.typed_settings.corpus.folder;
    Require(!data.corpus.empty() && IsDirectory(data.corpus), ErrorKind::kNotFound,
            s.database + ": its corpus folder '" + data.corpus +
                "' is not a folder; give the AIST++-layout corpus with --corpus DIR");
  }
  const std::string music = s.corpus.empty() ? db.typed_settings.corpus.music_folder : "";
  data.music = music.empty() ? (fs::path(data.corpus) / "music").string() : music;
  return data;
}

// The corpus's test split (indexer/corpus.h: its split file, ignore list and music), which the
// database must not hold.
indexer::Corpus TestSplit(const Data& data) {
  indexer::CorpusOptions options;
  options.corpus = data.corpus;
  options.music_folder = data.music;
  options.split = "test";
  indexer::Corpus corpus = indexer::DiscoverCorpus(options);
  Require(!corpus.tracks.empty(), ErrorKind::kInvalidInput,
          data.corpus + ": no test-split sequences with music (the quality suite holds them out)");
  return corpus;
}

// `count` of `items`, evenly spread (all of them when there are fewer).
template <typename T>
std::vector<T> EvenlySpread(const std::vector<T>& items, int count) {
  if (int(items.size()) <= count) return items;
  std::vector<T> out;
  for (int i = 0; i < count; ++i) out.push_back(items[std::size_t(i) * items.size() / count]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Sets of dances.

// Made as DanceSet{name, method, songs}; the set's maker fills the rest.
struct DanceSet {
  DanceSet(std::string set_name, std::string set_method, int song_count)
      : name(std::move(set_name)), method(std::move(set_method)), songs(song_count) {}
  std::string name, method;
  int songs = 0;
  std::vector<EvaluationMotion> motions;
  std::vector<double> stretches;  // every beat interval's (generated sets)
  double seconds = 0.0;
  std::vector<int> first_music;  // generated sets: each song's first retrieved piece (-1: none)
  // Generated sets, per dance (song s's dances are s * per_song ..): what every beat interval
  // plays, and how many intervals are in half time (two song beats) or double time.
  std::vector<std::vector<SourceSpan>> sources;
  std::vector<std::array<int, 3>> beat_kinds;  // intervals, half time, double time
  std::vector<std::string> song_names;         // generated sets: file stems
};

EvaluationMotion FromGeneration(const search::Generation& g, const storage::DatabaseIndex& db,
                                std::string name) {
  EvaluationMotion m;
  m.name = std::move(name);
  m.fps = g.dance.motion.fps;
  m.joints = motion::ForwardKinematics(g.dance.motion);
  m.music_beats = g.song.beats;
  std::vector<storage::ProvenancePiece> pieces;
  for (const auto* list : {&g.dance.segments, &g.dance.fills}) {
    for (const search::PlacedSegment& p : *list) pieces.push_back(search::ProvenancePieceOf(p, db));
  }
  m.junctions = eval::JunctionsOf(std::move(pieces));
  return m;
}

// `per_song` dances for every song, seeds 1..per_song (each its own random initial pose).
DanceSet GenerateSet(const search::Generator& generator, const std::string& name,
                     const std::string& method, const search::GenerateSettings& settings,
                     const std::vector<std::string>& songs, int per_song, ProgressSink& progress) {
  const auto start = Clock::now();
  const std::size_t jobs = songs.size() * std::size_t(per_song);
  std::vector<EvaluationMotion> motions(jobs);
  std::vector<std::vector<double>> stretches(jobs);
  std::vector<std::vector<SourceSpan>> sources(jobs);
  std::vector<std::array<int, 3>> beat_kinds(jobs, {0, 0, 0});
  std::vector<int> first_music(songs.size(), -1);
  std::atomic<std::size_t> done{0};
  progress.Begin("generate " + name + " (" + method + ")", jobs);
  tbb::parallel_for(std::size_t(0), jobs, [&](std::size_t job) {
    const std::string& song = songs[job / std::size_t(per_song)];
    const int seed = int(job % std::size_t(per_song)) + 1;
    search::GenerateSettings s = settings;
    s.seed = std::uint64_t(seed);
    s.init_pose = "random";
    const search::InitialPose initial = generator.LoadInitialPose("random", s.seed);
    const search::Generation g = generator.GenerateForFile(song, s, &initial);
    motions[job] = FromGeneration(g, generator.index(),
                                  fs::path(song).stem().string() + " seed " + std::to_string(seed));
    for (const search::PlacedSegment& p : g.dance.segments) {
      stretches[job].push_back(p.stretch);
      sources[job].push_back(
          {p.track, p.source_first_frame, p.source_last_frame, p.end_frame - p.start_frame});
      beat_kinds[job][0] += 1;
      beat_kinds[job][1] += p.song_beats == 2;
      beat_kinds[job][2] += p.source_beats == 2;
    }
    if (seed == 1 && !g.music.empty()) first_music[job / std::size_t(per_song)] = g.music[0].index;
    progress.Advance(++done);
  });
  progress.End();
  DanceSet set{name, method, int(songs.size())};
  set.motions = std::move(motions);
  set.seconds = Since(start);
  set.first_music = first_music;
  set.sources = std::move(sources);
  set.beat_kinds = std::move(beat_kinds);
  for (const std::vector<double>& s : stretches) {
    set.stretches.insert(set.stretches.end(), s.begin(), s.end());
  }
  for (const std::string& song : songs) set.song_names.push_back(fs::path(song).stem().string());
  return set;
}

// The held-out dances with the beats of their music (the floor).
DanceSet HeldOutSet(const indexer::Corpus& split, const std::vector<indexer::TrackSource>& tracks,
                    ProgressSink& progress) {
  std::vector<eval::MotionEntry> entries;
  std::vector<std::string> songs;
  for (const indexer::TrackSource& track : tracks) {
    entries.push_back(eval::FileEntry(track.path));
    entries.back().music = split.music[std::size_t(track.music)].path;
    songs.push_back(entries.back().music);
  }
  const eval::EntrySource source(std::move(entries), {}, eval::BeatsOfSongs(songs, progress));
  DanceSet set{"held-out", "(floor)",
               int(std::set<std::string>(songs.begin(), songs.end()).size())};
  for (int i = 0; i < source.size(); ++i) set.motions.push_back(source.Load(i));
  return set;
}

// The style-matched reference of a generated set: for each of its songs, `per_song` of the
// database's own dances to the piece retrieved first for it. A set of songs that all retrieve
// krump is scored against a database of ten styles, so even real dances of the retrieved pieces
// are far from the database's mean; this column says how much of a set's FID is its songs' mix
// of styles and how much is the generation. (They are the database's dances, so the figure is a
// little lower than held-out dances of those pieces would give.)
DanceSet MatchedSet(const DanceSet& generated, const std::string& db_folder, int per_song) {
  const std::vector<eval::MotionEntry> all = eval::DatabaseEntries(db_folder);
  std::vector<eval::MotionEntry> chosen;
  for (int music : generated.first_music) {
    std::vector<eval::MotionEntry> of_piece;
    for (const eval::MotionEntry& e : all) {
      if (music >= 0 && e.database->tracks[std::size_t(e.track)].music == music) {
        of_piece.push_back(e);
      }
    }
    const std::vector<eval::MotionEntry> spread = EvenlySpread(of_piece, per_song);
    chosen.insert(chosen.end(), spread.begin(), spread.end());
  }
  const eval::EntrySource source(std::move(chosen), {}, {});
  DanceSet set{generated.name, "(matched)", generated.songs};
  for (int i = 0; i < source.size(); ++i) set.motions.push_back(source.Load(i));
  return set;
}

// The floor's dances cut into half-second blocks in a seeded random order: every metric must
// score them worse than the floor, and nearly every seam above the sources' p99.
DanceSet ShuffledControl(const DanceSet& floor) {
  DanceSet set{"shuffled", "(control)", floor.songs};
  for (std::size_t d = 0; d < floor.motions.size(); ++d) {
    const EvaluationMotion& source = floor.motions[d];
    const int blocks = (source.joints.frames + kControlBlockFrames - 1) / kControlBlockFrames;
    std::vector<int> order(static_cast<std::size_t>(blocks));
    for (int b = 0; b < blocks; ++b) order[std::size_t(b)] = b;
    util::Random random(1000 + d);
    for (int b = blocks - 1; b > 0; --b) {
      std::swap(order[std::size_t(b)], order[random.Below(std::uint64_t(b) + 1)]);
    }
    EvaluationMotion m = source;
    m.name = source.name + " shuffled";
    m.joints.xyz.clear();
    std::vector<metrics::Junction> junctions;
    for (int b = 0; b < blocks; ++b) {
      const int first = order[std::size_t(b)] * kControlBlockFrames;
      const int last = std::min(source.joints.frames, first + kControlBlockFrames);
      if (b > 0) {
        const int frame = int(m.joints.xyz.size() / (motion::kJointCount * 3));
        junctions.push_back({frame, order[std::size_t(b)] != order[std::size_t(b) - 1] + 1});
      }
      m.joints.xyz.insert(
          m.joints.xyz.end(), source.joints.Frame(first),
          source.joints.Frame(first) + std::size_t(last - first) * motion::kJointCount * 3);
    }
    m.junctions = std::move(junctions);
    set.motions.push_back(std::move(m));
  }
  return set;
}

// ---------------------------------------------------------------------------------------------
// Scores.

struct DatabaseMeasures {
  std::vector<MotionMeasures> dances;  // by track
  MotionSummary motion;
  metrics::SeamReference seams;
};

DatabaseMeasures MeasureDatabase(const eval::EntrySource& db, ProgressSink& progress) {
  std::vector<MotionMeasures> measures(std::size_t(db.size()));
  std::vector<metrics::FrameMeasures> frames(std::size_t(db.size()));
  std::atomic<std::size_t> done{0};
  progress.Begin("measure the database's dances", measures.size());
  tbb::parallel_for(0, db.size(), [&](int i) {
    const EvaluationMotion m = db.Load(i);
    measures[std::size_t(i)] = MeasureMotion(m.joints, m.fps);
    frames[std::size_t(i)] = metrics::MeasureFrames(m.joints, m.fps);
    progress.Advance(++done);
  });
  progress.End();
  DatabaseMeasures out;
  out.motion = SummarizeMotions(measures);
  out.dances = std::move(measures);
  for (const metrics::FrameMeasures& f : frames) out.seams.Add(f);
  out.seams.Finish();
  return out;
}

metrics::EvaluationReport EvaluateSet(const DanceSet& set, const eval::EntrySource& db,
                                      metrics::MetricsMode mode, ProgressSink& progress) {
  metrics::EvaluationSettings settings;
  settings.mode = mode;
  settings.crop_frames = 0;  // whole dances: the sets' songs have different lengths
  const metrics::InMemoryMotions pred(set.motions);
  return metrics::Evaluate(pred, db, settings, &progress);
}

std::optional<double> FidOf(const std::optional<metrics::FidResult>& fid) {
  return fid ? std::optional<double>(fid->fid) : std::nullopt;
}

void AddNotes(const metrics::EvaluationReport& report, const DanceSet& set,
              std::vector<std::string>& notes) {
  for (const std::string& note : report.notes) {
    const std::string text = "evaluation of " + set.name + " " + set.method + ": " + note;
    const bool again = std::any_of(notes.begin(), notes.end(), [&](const std::string& n) {
      return n.size() >= note.size() && n.compare(n.size() - note.size(), note.size(), note) == 0;
    });
    if (!again) notes.push_back(text);
  }
}

// Dances' speeds over the database's: their mean joint speed, their hands' p99, and the speed
// at which the database danced what they play (`source_speed`, m/s; 0 when no span has a source).
struct SpeedRatios {
  double speed = 0.0, hand_p99 = 0.0, source = 0.0;
  double source_speed = 0.0;
};

SpeedRatios SpeedRatiosOf(const MotionSummary& motion, const std::vector<SourceSpan>& spans,
                          const DatabaseMeasures& reference) {
  SpeedRatios r;
  r.speed = motion.mean_joint_speed / reference.motion.mean_joint_speed;
  r.hand_p99 = motion.hand_p99_speed / reference.motion.hand_p99_speed;
  r.source_speed = SourceSpeed(spans, reference.dances);
  r.source = r.source_speed / reference.motion.mean_joint_speed;
  return r;
}

// The piece whose dances fill most of the spans' output frames (nullptr if none does).
const storage::MusicRecord* MostPlayedPiece(const std::vector<SourceSpan>& spans,
                                            const storage::DatabaseIndex& index) {
  std::map<int, long long> frames;
  for (const SourceSpan& span : spans) {
    if (span.track >= 0) frames[index.tracks[std::size_t(span.track)].music] += span.output_frames;
  }
  const auto most =
      std::max_element(frames.begin(), frames.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  return most == frames.end() ? nullptr : &index.music[std::size_t(most->first)];
}

// A generated set's figures song by song (its dances come song after song, as many per song).
std::vector<SongFigures> PerSong(const DanceSet& set, const metrics::SetScores& scores,
                                 const std::vector<MotionMeasures>& measures,
                                 const DatabaseMeasures& reference,
                                 const storage::DatabaseIndex& index) {
  std::vector<SongFigures> out;
  if (set.song_names.empty() || set.motions.empty()) return out;
  const std::size_t per_song = set.motions.size() / set.song_names.size();
  for (std::size_t s = 0; s < set.song_names.size(); ++s) {
    SongFigures f;
    f.song = set.song_names[s];
    std::vector<MotionMeasures> mine;
    std::vector<SourceSpan> spans;
    std::array<int, 3> kinds{0, 0, 0};
    double beat_align = 0.0;
    int scored = 0;
    for (std::size_t d = s * per_song; d < (s + 1) * per_song; ++d) {
      mine.push_back(measures[d]);
      spans.insert(spans.end(), set.sources[d].begin(), set.sources[d].end());
      for (int k = 0; k < 3; ++k) kinds[std::size_t(k)] += set.beat_kinds[d][std::size_t(k)];
      const metrics::MotionScores& m = scores.motions[d];
      if (m.beat_align) beat_align += *m.beat_align, ++scored;
      f.pfc += m.pfc / double(per_song);
    }
    f.dances = int(per_song);
    if (const storage::MusicRecord* piece = MostPlayedPiece(spans, index)) {
      f.music = piece->id, f.music_tempo_bpm = piece->tempo_bpm;
    }
    const SpeedRatios speeds = SpeedRatiosOf(SummarizeMotions(mine), spans, reference);
    f.speed_ratio = speeds.speed, f.hand_p99_ratio = speeds.hand_p99;
    f.source_speed_ratio = speeds.source;
    if (scored > 0) f.beat_align = beat_align / scored;
    if (kinds[0] > 0) {
      f.half_time_share = double(kinds[1]) / kinds[0];
      f.double_time_share = double(kinds[2]) / kinds[0];
    }
    const EvaluationMotion& first = set.motions[s * per_song];
    if (first.music_beats && first.music_beats->size() >= 2) {
      std::vector<double> intervals;
      for (std::size_t b = 1; b < first.music_beats->size(); ++b)
        intervals.push_back((*first.music_beats)[b] - (*first.music_beats)[b - 1]);
      f.tempo_bpm = 60.0 * first.fps / PercentileOf(intervals, 50.0);
    }
    out.push_back(f);
  }
  return out;
}

QualityColumn ScoreSet(const DanceSet& set, const eval::EntrySource& db,
                       const DatabaseMeasures& reference, const storage::DatabaseIndex& index,
                       ProgressSink& progress, DatabaseFigures* figures,
                       std::vector<std::string>& notes) {
  const metrics::EvaluationReport corrected =
      EvaluateSet(set, db, metrics::MetricsMode::kCorrected, progress);
  const metrics::EvaluationReport published =
      EvaluateSet(set, db, metrics::MetricsMode::kPublished, progress);
  AddNotes(corrected, set, notes);
  AddNotes(published, set, notes);
  if (figures) {
    figures->dist_k = corrected.dist_k_gt, figures->dist_g = corrected.dist_g_gt;
    figures->beat_align = corrected.gt.beat_align, figures->pfc = corrected.gt.pfc;
  }
  QualityColumn c;
  c.set = set.name, c.method = set.method, c.songs = set.songs;
  c.dances = int(set.motions.size());
  c.fid_k_corrected = FidOf(corrected.fid_k), c.fid_k_published = FidOf(published.fid_k);
  c.fid_g = FidOf(corrected.fid_g);
  c.dist_k = corrected.dist_k, c.dist_g = corrected.dist_g;
  c.beat_align = corrected.pred.beat_align, c.pfc = corrected.pred.pfc;
  std::vector<MotionMeasures> measures;
  for (const EvaluationMotion& m : set.motions) measures.push_back(MeasureMotion(m.joints, m.fps));
  const MotionSummary motion = SummarizeMotions(measures);
  std::vector<SourceSpan> all_sources;
  for (const auto& spans : set.sources)
    all_sources.insert(all_sources.end(), spans.begin(), spans.end());
  const SpeedRatios speeds = SpeedRatiosOf(motion, all_sources, reference);
  c.speed_ratio = speeds.speed, c.hand_p99_ratio = speeds.hand_p99;
  if (speeds.source_speed > 0.0) {
    c.source_speed_ratio = speeds.source;
    c.speed_over_sources = motion.mean_joint_speed / speeds.source_speed;
  }
  c.pelvis_max_distance = motion.pelvis_max_distance;
  c.pelvis_median_distance = motion.pelvis_median_distance;
  if (!set.stretches.empty()) {
    const auto good = std::count_if(set.stretches.begin(), set.stretches.end(), [](double s) {
      return s >= search::kFitLow && s <= search::kFitHigh;  // near the danced speed
    });
    c.stretch_in_range = double(good) / double(set.stretches.size());
    c.median_stretch = PercentileOf(set.stretches, 50.0);
  }
  if (corrected.seams) {
    c.junctions = corrected.seams->junctions;
    c.transition_share = corrected.seams->transition_share;
    c.jump_outlier_share = corrected.seams->jump_outlier_share;
    c.jerk_outlier_share = corrected.seams->jerk_outlier_share;
  }
  c.generation_seconds = set.seconds;
  c.per_song = PerSong(set, corrected.pred, measures, reference, index);
  return c;
}

}  // namespace

void QualitySettings::Validate() const {
  Require(dances_per_set >= 2, ErrorKind::kUsage,
          "the quality suite needs at least 2 dances per set (FID)");
  Require(!workdir.empty(), ErrorKind::kUsage, "-o: the work folder is empty");
}

std::string DefaultSongsFolder() {
  const fs::path music = fs::path(SharedFolder()) / "data" / "music";
  return IsDirectory(music) ? music.string() : std::string();
}

std::vector<std::string> SongsIn(const std::string& folder, const char* option) {
  Require(IsDirectory(folder), ErrorKind::kNotFound,
          folder + ": no such folder (" + std::string(option) + ")");
  std::vector<std::string> songs;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const std::string stem = entry.path().stem().string();
    if (entry.is_regular_file() && storage::HasAudioFileExtension(entry.path().string()) &&
        stem.rfind("click", 0) != 0) {
      songs.push_back(entry.path().string());
    }
  }
  std::sort(songs.begin(), songs.end());
  Require(!songs.empty(), ErrorKind::kInvalidInput,
          folder + ": no songs (audio files other than click tracks) in this folder (" +
              std::string(option) + ")");
  return songs;
}

namespace {

// --songs DIR, else the shared music.
std::string RealSongsFolder(const QualitySettings& s) {
  if (!s.songs.empty()) return s.songs;
  const std::string folder = DefaultSongsFolder();
  Require(!folder.empty(), ErrorKind::kNotFound,
          "no real songs: ../shared/data/music (beside the source tree, or under CHOREO_SHARED) "
          "is not a folder; give --songs DIR");
  return folder;
}

DatabaseFigures FiguresOf(const std::string& folder, const eval::EntrySource& db,
                          const DatabaseMeasures& reference) {
  DatabaseFigures figures;
  figures.folder = folder;
  figures.dances = db.size();
  figures.mean_joint_speed = reference.motion.mean_joint_speed;
  figures.hand_p99_speed = reference.motion.hand_p99_speed;
  figures.pelvis_max_distance = reference.motion.pelvis_max_distance;
  const double percentile = metrics::SeamSettings{}.outlier_percentile;
  figures.jump_p99 = reference.seams.JumpPercentile(percentile);
  figures.jerk_p99 = reference.seams.JerkPercentile(percentile);
  return figures;
}

}  // namespace

QualityResult RunQualitySuite(const QualitySettings& s, ProgressSink& progress) {
  s.Validate();
  const auto start = Clock::now();
  const std::string songs_folder = RealSongsFolder(s);
  const std::vector<std::string> real_songs = SongsIn(songs_folder, "--songs");
  const int per_set = s.quick ? std::min(12, s.dances_per_set) : s.dances_per_set;

  const Data built = s.database.empty() ? BuildSyntheticData(s, progress) : Data{};
  const std::string db_folder = s.database.empty() ? built.database : s.database;
  auto index =
      std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(db_folder));
  const Data data = s.database.empty() ? built : GivenData(s, *index);
  QualityResult result;
  const std::string& split = index->typed_settings.corpus.split;
  if (split != "train") {
    result.notes.push_back(db_folder + " was indexed from split '" + split +
                           "', not 'train': the held-out dances may be in it");
  }
  const indexer::Corpus split_corpus = TestSplit(data);
  std::vector<std::string> test_songs;
  for (const indexer::MusicSource& music : split_corpus.music) test_songs.push_back(music.path);
  const eval::EntrySource db(eval::DatabaseEntries(db_folder), {}, {});
  const DatabaseMeasures reference = MeasureDatabase(db, progress);
  result.database = FiguresOf(db_folder, db, reference);

  const auto per_song = [&](std::size_t songs) { return int((per_set + songs - 1) / songs); };
  result.inputs = {data.corpus,
                   songs_folder,
                   s.quick,
                   per_set,
                   per_song(test_songs.size()),
                   per_song(real_songs.size())};
  const search::Generator generator(index);
  std::vector<DanceSet> sets;
  for (const auto& [name, songs] : {std::pair{std::string("test-split"), test_songs},
                                    std::pair{std::string("real songs"), real_songs}}) {
    sets.push_back(GenerateSet(generator, name, "default", search::GenerateSettings{}, songs,
                               per_song(songs.size()), progress));
    sets.push_back(GenerateSet(generator, name, "paper", search::PaperSettings(), songs,
                               per_song(songs.size()), progress));
    if (name == "real songs") {
      sets.push_back(MatchedSet(sets[sets.size() - 2], db_folder, per_song(songs.size())));
    }
  }
  sets.push_back(HeldOutSet(split_corpus, EvenlySpread(split_corpus.tracks, per_set), progress));
  sets.push_back(ShuffledControl(sets.back()));
  for (const DanceSet& set : sets) {
    const bool first = result.columns.empty();  // its evaluation gives the database's own scores
    result.columns.push_back(ScoreSet(set, db, reference, *index, progress,
                                      first ? &result.database : nullptr, result.notes));
  }
  result.seconds = Since(start);
  return result;
}

}  // namespace choreo::bench
