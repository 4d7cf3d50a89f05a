#include "search/generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "core/motion/forward_kinematics.h"
#include "core/util/random.h"
#include "core/util/timing.h"
#include "search/provenance.h"
#include "search/transition_costs.h"
#include "storage/audio_file.h"
#include "storage/motion_io.h"

namespace choreo::search {
namespace {

using util::Clock;
using util::ProcessCpuSeconds;

// Wall and CPU time of a phase, added to both timings at Stop.
class PhaseClock {
 public:
  PhaseClock() : wall_(Clock::now()), cpu_(ProcessCpuSeconds()) {}
  void Stop(double* wall, double* cpu) {
    *wall += std::chrono::duration<double>(Clock::now() - wall_).count();
    *cpu += ProcessCpuSeconds() - cpu_;
    wall_ = Clock::now();
    cpu_ = ProcessCpuSeconds();
  }

 private:
  Clock::time_point wall_;
  double cpu_;
};

std::shared_ptr<const PdfTable> MusicTable(const storage::DatabaseIndex& index) {
  Require(!index.music.empty(), ErrorKind::kInvalidInput,
          index.folder + ": the database has no music");
  const int K = index.clusters();
  std::vector<float> pdfs;
  pdfs.reserve(index.music.size() * K);
  for (const storage::MusicRecord& m : index.music) {
    Require(static_cast<int>(m.pdf.size()) == K, ErrorKind::kFormat,
            index.folder + ": music " + m.id + " has a PDF of " + std::to_string(m.pdf.size()) +
                " bins, the codebook " + std::to_string(K));
    pdfs.insert(pdfs.end(), m.pdf.begin(), m.pdf.end());
  }
  return std::make_shared<const PdfTable>(std::move(pdfs), K);
}

InitialPose PoseOf(const motion::Motion& m, int frame) {
  InitialPose pose;
  pose.root = m.root_positions[frame];
  pose.rotations.assign(
      m.local_rotations.begin() + std::ptrdiff_t(frame) * motion::kJointCount,
      m.local_rotations.begin() + std::ptrdiff_t(frame + 1) * motion::kJointCount);
  std::vector<double> xyz(motion::kJointCount * 3);
  motion::ForwardKinematicsPose(pose.root, pose.rotations.data(), xyz.data());
  pose.joints.assign(xyz.begin(), xyz.end());
  return pose;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The song beats one source beat can be played over: 1, and with beat multiples 1/2 (double
// time) and 2 (half time, unless it is off).
std::vector<double> Multiples(const DpSettings& dp) {
  std::vector<double> m = {1.0};
  if (dp.beat_multiples) m.push_back(0.5);
  if (dp.beat_multiples && dp.half_time) m.push_back(2.0);
  return m;
}

// d_t: how far (log ratio) a piece's beat is from the song's at the best multiple.
double TempoTerm(double song_beat, double piece_beat, const DpSettings& dp) {
  double best = std::numeric_limits<double>::infinity();
  for (double m : Multiples(dp)) {
    best = std::min(best, std::abs(std::log(m * song_beat / piece_beat)));
  }
  return best;
}

}  // namespace

void GenerateSettings::Validate() const {
  Require(n_music >= 1, ErrorKind::kUsage, "--n-music must be >= 1");
  Require(std::isfinite(tempo_weight) && tempo_weight >= 0, ErrorKind::kUsage,
          "--tempo-weight must be >= 0");
  Require(fitting_candidates >= 0, ErrorKind::kUsage, "--fitting-candidates must be >= 0");
  Require(max_music >= n_music, ErrorKind::kUsage, "--max-music must be >= --n-music");
  dp.Validate();
  assembly.Validate();
}

GenerateSettings PaperSettings() {
  GenerateSettings s;
  s.n_music = kDefaultMusicPieces;
  s.tempo_weight = 0.0;
  s.fitting_candidates = 0;
  s.max_music = std::max(s.max_music, s.n_music);
  s.dp.lambda = DpSettings{}.lambda;  // the paper's 1.0
  s.dp.beat_multiples = false;
  s.dp.stretch_weight = 0.0;
  s.assembly.seam = SeamKind::kBlend;
  s.assembly.floor_radius = 0.0;
  s.assembly.foot_lock.enabled = false;
  s.assembly.half_time_accent = 0.0;  // (the paper has no half time; uniform warps throughout)
  return s;
}

Generator::Generator(std::shared_ptr<const storage::DatabaseIndex> index,
                     const RetrieverSettings& retriever)
    : index_(std::move(index)) {
  index_->codebook.Validate();
  pdf_epsilon_ = index_->typed_settings.pdf_epsilon;  // validated when the manifest was read
  retriever_ = MakeRetriever(MusicTable(*index_), retriever);
  tracks_ = std::make_unique<TrackCache>(*index_);
  for (const storage::MusicRecord& m : index_->music) {
    std::vector<double> lengths;
    for (int t : m.tracks) {
      const storage::TrackRecord& track = index_->tracks[t];
      for (int s = track.first_segment; s < track.first_segment + track.segment_count; ++s) {
        lengths.push_back(index_->segments[s].last_frame - index_->segments[s].first_frame);
      }
    }
    piece_beat_frames_.push_back(Median(lengths));
  }
}

void Generator::RetrieveMusic(const SongAnalysis& song, const GenerateSettings& settings,
                              Generation* g) const {
  const std::vector<double> lengths(song.segment_lengths.begin(), song.segment_lengths.end());
  const double song_beat = Median(lengths);
  const bool tempo = settings.tempo_weight > 0.0 && song_beat > 0.0;
  if (!tempo && settings.fitting_candidates == 0) {  // the paper's: the n closest by sym-KL
    g->music = retriever_->Query(song.pdf.data(), settings.n_music);
    g->music_tempo_terms.assign(g->music.size(), 0.0);
    return;
  }
  const int pieces = static_cast<int>(index_->music.size());
  const int shortlist = std::min(pieces, std::max({settings.n_music, 4 * settings.max_music, 32}));
  std::vector<Neighbor> ranked = retriever_->Query(song.pdf.data(), shortlist);
  std::vector<double> terms(ranked.size(), 0.0), key(ranked.size());
  for (std::size_t r = 0; r < ranked.size(); ++r) {
    const double beat = piece_beat_frames_[ranked[r].index];
    if (tempo && beat > 0.0) terms[r] = TempoTerm(song_beat, beat, settings.dp);
    key[r] = ranked[r].distance + settings.tempo_weight * terms[r];
  }
  std::vector<std::size_t> order(ranked.size());
  for (std::size_t r = 0; r < order.size(); ++r) order[r] = r;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  // Take pieces until enough of their segments fit the song's median beat.
  const std::vector<double> multiples = Multiples(settings.dp);
  int fitting = 0;
  for (std::size_t r : order) {
    const bool enough = int(g->music.size()) >= settings.n_music &&
                        (fitting >= settings.fitting_candidates || song_beat <= 0.0);
    if (enough || int(g->music.size()) >= settings.max_music) break;
    g->music.push_back(ranked[r]);
    g->music_tempo_terms.push_back(terms[r]);
    for (int t : index_->music[ranked[r].index].tracks) {
      const storage::TrackRecord& track = index_->tracks[t];
      for (int s = track.first_segment; s < track.first_segment + track.segment_count; ++s) {
        const double length = index_->segments[s].last_frame - index_->segments[s].first_frame;
        fitting += std::any_of(multiples.begin(), multiples.end(), [&](double m) {
          const double stretch = m * song_beat / length;
          return stretch >= kFitLow && stretch <= kFitHigh;
        });
      }
    }
  }
}

Generation Generator::Generate(const audio::MusicFeatures& features,
                               const GenerateSettings& settings, const InitialPose* initial) const {
  settings.Validate();
  const storage::DatabaseIndex& index = *index_;
  const double fps = index.typed_settings.fps;
  Require(std::abs(features.fps - fps) < 1e-9, ErrorKind::kInvalidInput,
          "the song was analysed at " + std::to_string(features.fps) + " fps, the database is at " +
              std::to_string(fps) + " fps");
  Generation g;
  PhaseClock clock;
  g.song = AnalyzeSong(features, index.codebook, pdf_epsilon_);
  clock.Stop(&g.timings.analysis, &g.cpu_timings.analysis);
  if (g.song.segments() == 0) {
    g.warnings.push_back("the song has " + std::to_string(g.song.beats.size()) +
                         " beat(s), so no beat interval: the dance is not beat-aligned");
  }
  RetrieveMusic(g.song, settings, &g);
  std::vector<int> pieces;
  for (const Neighbor& n : g.music) pieces.push_back(n.index);
  PoolSettings pool_settings;
  pool_settings.min_stretch = settings.dp.min_stretch;
  pool_settings.max_stretch = settings.dp.max_stretch;
  pool_settings.beat_multiples = settings.dp.beat_multiples;
  g.pool = MakeCandidatePool(index, pieces, g.song.segment_lengths, pool_settings);
  Require(g.pool.size() > 0, ErrorKind::kInvalidInput,
          index.folder + ": the retrieved music has no dance segments");
  clock.Stop(&g.timings.retrieval, &g.cpu_timings.retrieval);

  std::vector<float> transitions;
  std::vector<float> initial_costs;
  if (g.song.segments() > 0) transitions = TransitionCosts(g.pool);
  if (initial) initial_costs = InitialCosts(g.pool, initial->joints.data());
  clock.Stop(&g.timings.kernel, &g.cpu_timings.kernel);

  int fallback = 0;
  if (g.song.segments() > 0) {
    DpProblem problem;
    problem.steps = g.song.segments();
    problem.candidates = g.pool.size();
    problem.bins = index.clusters();
    problem.input_lengths = g.song.segment_lengths.data();
    problem.input_pdfs = g.song.cumulative_pdfs.data();
    problem.candidate_lengths = g.pool.lengths.data();
    problem.candidate_histograms = g.pool.histograms.data();
    problem.transitions = transitions.data();
    problem.initial_costs = initial ? initial_costs.data() : nullptr;
    std::vector<int> continuation(g.pool.size(), -1);
    for (int c = 0; c + 1 < g.pool.size(); ++c) {
      if (g.pool.predecessor[c + 1] == c) continuation[c] = c + 1;
    }
    problem.continuation = continuation.data();
    DpSettings dp = settings.dp;
    dp.pdf_epsilon = pdf_epsilon_;
    g.solution = SolveDp(problem, dp);
    if (!g.solution.relaxed_steps.empty()) {
      g.warnings.push_back(std::to_string(g.solution.relaxed_steps.size()) +
                           " beat interval(s) fit no segment within the stretch limits");
    }
  } else if (initial) {  // no beats: the candidate whose first pose is nearest the initial one
    for (int c = 1; c < g.pool.size(); ++c) {
      if (initial_costs[c] < initial_costs[fallback]) fallback = c;
    }
  }
  clock.Stop(&g.timings.dp, &g.cpu_timings.dp);

  g.dance = AssembleDance(index, *tracks_, g.song, g.pool, g.solution.path, initial,
                          settings.assembly, fallback);
  clock.Stop(&g.timings.synthesis, &g.cpu_timings.synthesis);
  for (const std::string& w : g.warnings) log::Warn(w);
  return g;
}

Generation Generator::GenerateForFile(const std::string& song_path,
                                      const GenerateSettings& settings,
                                      const InitialPose* initial) const {
  PhaseClock clock;
  audio::AnalysisSettings analysis;
  analysis.fps = index_->typed_settings.fps;
  // As the database's music was analysed; databases from before the setting used librosa's.
  analysis.cqt = index_->typed_settings.chroma_cqt;
  const audio::MusicFeatures features = storage::AnalyzeAudioFile(song_path, analysis);
  double wall = 0.0, cpu = 0.0;
  clock.Stop(&wall, &cpu);
  Generation g = Generate(features, settings, initial);
  g.timings.analysis += wall;
  g.cpu_timings.analysis += cpu;
  return g;
}

InitPoseSpec ParseInitPoseSpec(const std::string& spec) {
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon + 1 == spec.size() || colon + 1 + 9 < spec.size() ||
      spec.find_first_not_of("0123456789", colon + 1) != std::string::npos) {
    return {spec, 0};  // no frame, or too many digits to be one (then the file is not found)
  }
  return {spec.substr(0, colon), std::stoll(spec.substr(colon + 1))};
}

InitialPose Generator::LoadInitialPose(const std::string& spec, std::uint64_t seed) const {
  if (spec == "random") {
    Require(!index_->segments.empty(), ErrorKind::kInvalidInput,
            index_->folder + ": the database has no segments to take a pose from");
    util::Random random(seed);
    const storage::SegmentRecord& seg = index_->segments[random.Below(index_->segments.size())];
    return PoseOf(*tracks_->Motion(seg.track), seg.first_frame);
  }
  const InitPoseSpec parsed = ParseInitPoseSpec(spec);
  const std::string& file = parsed.file;
  const long long frame = parsed.frame;
  const motion::Motion m = storage::ReadMotion(file);
  Require(frame < m.FrameCount(), ErrorKind::kUsage,
          file + ": --init-pose frame " + std::to_string(frame) + " is past its last frame (" +
              std::to_string(m.FrameCount() - 1) + ")");
  return PoseOf(m, static_cast<int>(frame));
}

void WriteGeneration(const std::string& output, const std::string& song_path,
                     const GenerateSettings& settings, Generation* generation,
                     const Generator& generator, bool compress) {
  PhaseClock clock;
  storage::MotionWriteOptions options;
  options.compress = compress;
  options.attributes["generator"] = "choreo generate";
  options.attributes["song"] = song_path;
  options.attributes["database"] = generator.index().folder;
  const nlohmann::json provenance =
      ProvenanceJson(*generation, generator, settings, song_path, output);
  options.provenance_json = provenance.dump();
  storage::WriteMotion(output, generation->dance.motion, options);
  WriteProvenance(ProvenancePath(output), provenance, output);
  clock.Stop(&generation->timings.writing, &generation->cpu_timings.writing);
}

}  // namespace choreo::search
