#include "search/generator.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <random>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "core/motion/forward_kinematics.h"
#include "search/provenance.h"
#include "search/transition_costs.h"
#include "storage/audio_file.h"
#include "storage/motion_io.h"

namespace choreo::search {
namespace {

using Clock = std::chrono::steady_clock;

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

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

}  // namespace

void GenerateSettings::Validate() const {
  Require(n_music >= 1, ErrorKind::kUsage, "--n-music must be >= 1");
  dp.Validate();
}

Generator::Generator(std::shared_ptr<const storage::DatabaseIndex> index,
                     const RetrieverSettings& retriever)
    : index_(std::move(index)) {
  index_->codebook.Validate();
  pdf_epsilon_ = index_->settings.value("pdf_epsilon", 0.5);
  Require(pdf_epsilon_ > 0 && std::isfinite(pdf_epsilon_), ErrorKind::kFormat,
          index_->folder + ": the database's pdf_epsilon is not positive");
  retriever_ = MakeRetriever(MusicTable(*index_), retriever);
  tracks_ = std::make_unique<TrackCache>(*index_);
}

Generation Generator::Generate(const audio::MusicFeatures& features,
                               const GenerateSettings& settings, const InitialPose* initial) const {
  settings.Validate();
  const storage::DatabaseIndex& index = *index_;
  const double fps = index.settings.value("fps", 60.0);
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
  g.music = retriever_->Query(g.song.pdf.data(), settings.n_music);
  std::vector<int> pieces;
  for (const Neighbor& n : g.music) pieces.push_back(n.index);
  PoolSettings pool_settings;
  pool_settings.min_stretch = settings.dp.min_stretch;
  pool_settings.max_stretch = settings.dp.max_stretch;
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

  g.synthesis = Synthesize(index, *tracks_, g.song, g.pool, g.solution.path, initial,
                           settings.synthesis, fallback);
  clock.Stop(&g.timings.synthesis, &g.cpu_timings.synthesis);
  for (const std::string& w : g.warnings) log::Warn(w);
  return g;
}

Generation Generator::GenerateForFile(const std::string& song_path,
                                      const GenerateSettings& settings,
                                      const InitialPose* initial) const {
  PhaseClock clock;
  audio::AnalysisSettings analysis;
  analysis.fps = index_->settings.value("fps", 60.0);
  // As the database's music was analysed; databases from before the setting used librosa's.
  analysis.cqt = audio::ParseCqtAlgorithm(index_->settings.value("chroma_cqt", "librosa"));
  const audio::MusicFeatures features = storage::AnalyzeAudioFile(song_path, analysis);
  double wall = 0.0, cpu = 0.0;
  clock.Stop(&wall, &cpu);
  Generation g = Generate(features, settings, initial);
  g.timings.analysis += wall;
  g.cpu_timings.analysis += cpu;
  return g;
}

InitialPose Generator::LoadInitialPose(const std::string& spec, std::uint64_t seed) const {
  if (spec == "random") {
    Require(!index_->segments.empty(), ErrorKind::kInvalidInput,
            index_->folder + ": the database has no segments to take a pose from");
    std::mt19937_64 rng(seed);
    const int s = static_cast<int>(rng() % index_->segments.size());
    const storage::SegmentRecord& seg = index_->segments[s];
    return PoseOf(*tracks_->Motion(seg.track), seg.first_frame);
  }
  std::string file = spec;
  int frame = 0;
  const std::size_t colon = spec.rfind(':');
  if (colon != std::string::npos && colon + 1 < spec.size() &&
      spec.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
    file = spec.substr(0, colon);
    frame = std::stoi(spec.substr(colon + 1));
  }
  const motion::Motion m = storage::ReadMotion(file);
  Require(frame < m.FrameCount(), ErrorKind::kUsage,
          file + ": --init-pose frame " + std::to_string(frame) + " is past its last frame (" +
              std::to_string(m.FrameCount() - 1) + ")");
  return PoseOf(m, frame);
}

void WriteGeneration(const std::string& output, const std::string& song_path,
                     const GenerateSettings& settings, Generation* generation,
                     const Generator& generator) {
  PhaseClock clock;
  storage::MotionWriteOptions options;
  options.attributes["generator"] = "choreo generate";
  options.attributes["song"] = song_path;
  options.attributes["database"] = generator.index().folder;
  storage::WriteMotion(output, generation->synthesis.motion, options);
  WriteProvenance(ProvenancePath(output),
                  ProvenanceJson(*generation, generator, settings, song_path, output));
  clock.Stop(&generation->timings.writing, &generation->cpu_timings.writing);
}

GenerateSettings PaperSettings() {
  return GenerateSettings{};
}

}  // namespace choreo::search
