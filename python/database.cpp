// choreo.index and choreo.Database: indexer/'s database build (`choreo index`) and search/'s
// generation of a dance for a song (`choreo generate`), with the CLI's settings as keywords.
#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <mutex>

#include "core/error.h"
#include "indexer/index_builder.h"
#include "python/bindings.h"
#include "search/generator.h"
#include "search/provenance.h"
#include "storage/dance_database.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::python {
namespace {

// Keyword settings applied one by one: each known name sets its field, any other is a usage
// error that lists the known names.
template <typename Settings>
using Setter = std::function<void(const py::handle& value, Settings* settings)>;

template <typename Settings>
void ApplyKeywords(const py::kwargs& keywords, const std::map<std::string, Setter<Settings>>& known,
                   const std::string& call, Settings* settings) {
  for (const auto& [key, value] : keywords) {
    const std::string name = py::str(key).cast<std::string>();
    const auto setter = known.find(name);
    if (setter == known.end()) {
      std::string names;
      for (const auto& entry : known) names += (names.empty() ? "" : ", ") + entry.first;
      throw Error(ErrorKind::kUsage, call + ": unknown setting '" + name + "' (" + names + ")");
    }
    try {
      setter->second(value, settings);
    } catch (const py::cast_error&) {
      throw Error(ErrorKind::kUsage, call + ": " + name + " has the wrong type (" +
                                         py::str(py::type::of(value)).cast<std::string>() + ")");
    }
  }
}

// A setter that casts the value to the field's type.
template <typename Settings, typename T>
Setter<Settings> Field(T& (*field)(Settings&)) {
  return [field](const py::handle& value, Settings* s) { field(*s) = value.cast<T>(); };
}

using indexer::IndexSettings;
using search::GenerateSettings;

// The keywords of Database.generate: `choreo generate`'s options, '-' as '_' (lambda_ for
// --lambda; a --no-X flag is X=False).
const std::map<std::string, Setter<GenerateSettings>>& GenerateKeywords() {
  using S = GenerateSettings;
  static const std::map<std::string, Setter<S>> keywords = {
      {"n_music", Field<S, int>([](S& s) -> int& { return s.n_music; })},
      {"lambda_", Field<S, double>([](S& s) -> double& { return s.dp.lambda; })},
      {"beam", Field<S, int>([](S& s) -> int& { return s.dp.beam; })},
      {"seed", Field<S, std::uint64_t>([](S& s) -> std::uint64_t& { return s.seed; })},
      {"min_stretch", Field<S, double>([](S& s) -> double& { return s.dp.min_stretch; })},
      {"max_stretch", Field<S, double>([](S& s) -> double& { return s.dp.max_stretch; })},
      {"blend", Field<S, bool>([](S& s) -> bool& { return s.assembly.blend; })},
      {"tempo_weight", Field<S, double>([](S& s) -> double& { return s.tempo_weight; })},
      {"fitting_candidates", Field<S, int>([](S& s) -> int& { return s.fitting_candidates; })},
      {"max_music", Field<S, int>([](S& s) -> int& { return s.max_music; })},
      {"stretch_weight", Field<S, double>([](S& s) -> double& { return s.dp.stretch_weight; })},
      {"beat_multiples", Field<S, bool>([](S& s) -> bool& { return s.dp.beat_multiples; })},
      {"half_time", Field<S, bool>([](S& s) -> bool& { return s.dp.half_time; })},
      {"seam_half_life",
       Field<S, double>([](S& s) -> double& { return s.assembly.half_life_seconds; })},
      {"floor_radius", Field<S, double>([](S& s) -> double& { return s.assembly.floor_radius; })},
      {"floor_pull", Field<S, double>([](S& s) -> double& { return s.assembly.floor_pull; })},
      {"half_time_accent",
       Field<S, double>([](S& s) -> double& { return s.assembly.half_time_accent; })},
      {"foot_lock", Field<S, bool>([](S& s) -> bool& { return s.assembly.foot_lock.enabled; })},
      {"foot_lock_speed",
       Field<S, double>([](S& s) -> double& { return s.assembly.foot_lock.max_speed; })},
      {"foot_lock_height",
       Field<S, double>([](S& s) -> double& { return s.assembly.foot_lock.max_height; })},
      {"foot_lock_release",
       Field<S, int>([](S& s) -> int& { return s.assembly.foot_lock.release_frames; })},
      {"seam",
       [](const py::handle& value, S* s) {
         const std::string seam = value.cast<std::string>();
         Require(seam == "inertialize" || seam == "blend", ErrorKind::kUsage,
                 "seam must be 'inertialize' or 'blend', got '" + seam + "'");
         s->assembly.seam =
             seam == "blend" ? search::SeamKind::kBlend : search::SeamKind::kInertialize;
       }},
  };
  return keywords;
}

// The keywords of choreo.index: `choreo index`'s options, '-' as '_' (cache=False for
// --no-cache).
const std::map<std::string, Setter<IndexSettings>>& IndexKeywords() {
  using S = IndexSettings;
  static const std::map<std::string, Setter<S>> keywords = {
      {"music", [](const py::handle& v, S* s) { s->corpus.music_folder = PathString(v); }},
      {"manifest", [](const py::handle& v, S* s) { s->corpus.manifest = PathString(v); }},
      {"split",
       [](const py::handle& v, S* s) {
         const std::string split = v.cast<std::string>();
         Require(split == "train" || split == "val" || split == "test" || split == "all",
                 ErrorKind::kUsage, "split must be train, val, test or all, got '" + split + "'");
         s->corpus.split = split;
       }},
      {"clusters", Field<S, int>([](S& s) -> int& { return s.codebook.clusters; })},
      {"pca", Field<S, int>([](S& s) -> int& { return s.codebook.pca_dim; })},
      {"seed", Field<S, std::uint64_t>([](S& s) -> std::uint64_t& { return s.codebook.seed; })},
      {"iterations", Field<S, int>([](S& s) -> int& { return s.codebook.max_iterations; })},
      {"sample",
       Field<S, std::size_t>([](S& s) -> std::size_t& { return s.codebook.sample_limit; })},
      {"epsilon", Field<S, double>([](S& s) -> double& { return s.pdf_epsilon; })},
      {"aist_tempo_hints", Field<S, bool>([](S& s) -> bool& { return s.aist_tempo_hints; })},
      {"strict", Field<S, bool>([](S& s) -> bool& { return s.strict; })},
      {"shard_frames",
       Field<S, std::int64_t>([](S& s) -> std::int64_t& { return s.shard_frames; })},
      {"gzip", Field<S, int>([](S& s) -> int& { return s.gzip_level; })},
      {"cache", Field<S, bool>([](S& s) -> bool& { return s.use_cache; })},
      {"cqt",
       [](const py::handle& v, S* s) { s->cqt = audio::ParseCqtAlgorithm(v.cast<std::string>()); }},
  };
  return keywords;
}

py::dict SummaryDict(const indexer::IndexSummary& s) {
  py::dict out;
  out["layout"] = s.layout;
  out["tracks"] = s.tracks;
  out["music"] = s.music;
  out["segments"] = s.segments;
  out["frames"] = s.frames;
  out["motion_hours"] = s.motion_hours;
  out["shards"] = s.shards;
  out["shards_reused"] = s.shards_reused;
  out["database_bytes"] = s.database_bytes;
  out["music_analysed"] = s.music_analysed;
  out["music_cached"] = s.music_cached;
  out["motions_read"] = s.motions_read;
  out["motions_cached"] = s.motions_cached;
  out["trimmed"] = s.trimmed;
  out["ignored"] = s.ignored;
  out["outside_split"] = s.outside_split;
  out["seconds"] =
      py::dict(py::arg("pass1") = s.pass1_seconds, py::arg("codebook") = s.codebook_seconds,
               py::arg("pass2") = s.pass2_seconds);
  py::list problems;
  for (const indexer::Problem& p : s.problems) problems.append(p.ToString());
  out["problems"] = problems;
  return out;
}

py::dict Index(const py::object& corpus, const py::object& out, const py::object& progress,
               const std::optional<int>& threads, const py::kwargs& keywords) {
  IndexSettings settings;
  settings.corpus.corpus = corpus.is_none() ? std::string() : PathString(corpus);
  settings.output = PathString(out);
  ApplyKeywords(keywords, IndexKeywords(), "index", &settings);
  if (settings.corpus.manifest.empty() &&
      storage::LowerExtension(settings.corpus.corpus) == "csv") {
    settings.corpus.manifest = settings.corpus.corpus;
    settings.corpus.corpus.clear();
  }
  Require(!settings.corpus.corpus.empty() || !settings.corpus.manifest.empty(), ErrorKind::kUsage,
          "index: give a corpus folder or manifest='FILE.csv'");
  PythonProgress sink(progress);
  indexer::IndexSummary summary;
  {
    const ThreadScope scope(threads);
    py::gil_scoped_release release;
    summary = indexer::BuildDatabase(settings, sink);
  }
  sink.RethrowCallbackError();
  return SummaryDict(summary);
}

search::RetrieverSettings Retriever(const std::string& kind) {
  search::RetrieverSettings r;
  Require(kind == "auto" || kind == "exact" || kind == "flann", ErrorKind::kUsage,
          "retriever must be auto, exact or flann, got '" + kind + "'");
  r.kind = kind == "exact"   ? search::RetrieverSettings::Kind::kExact
           : kind == "flann" ? search::RetrieverSettings::Kind::kFlann
                             : search::RetrieverSettings::Kind::kAuto;
  return r;
}

// A dance database opened for generation. The retriever's index depends on the seed (as
// `choreo generate --seed` builds it), so there is a Generator per seed asked for.
class Database {
 public:
  Database(const py::object& path, const std::string& retriever)
      : retriever_(Retriever(retriever)) {
    const std::string folder = PathString(path);
    py::gil_scoped_release release;
    index_ = std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(folder));
  }

  py::object Info() const {
    return JsonToPython(storage::DescribeDatabaseJson(index_->folder, *index_).dump());
  }

  py::tuple Generate(const py::object& song, const std::optional<std::string>& init_pose,
                     const py::object& output, bool paper, const std::optional<int>& threads,
                     const py::kwargs& keywords) {
    GenerateSettings settings = paper ? search::PaperSettings() : GenerateSettings{};
    ApplyKeywords(keywords, GenerateKeywords(), "generate", &settings);
    settings.Validate();
    settings.init_pose = init_pose.value_or("");
    const std::string song_path = PathString(song);
    const std::string out = output.is_none() ? std::string() : PathString(output);
    if (!out.empty()) {
      Require(storage::IsMotionOutputFile(out), ErrorKind::kUsage,
              out + ": the output must be a .bvh, .pkl, .npz, .h5, .gltf or .glb motion file");
      storage::EnsureParentFolder(out);
    }
    std::string provenance;
    motion::Motion dance;
    {
      const ThreadScope scope(threads);
      py::gil_scoped_release release;
      const search::Generator& generator = GeneratorFor(settings.seed);
      std::unique_ptr<search::InitialPose> initial;
      if (!settings.init_pose.empty()) {
        initial = std::make_unique<search::InitialPose>(
            generator.LoadInitialPose(settings.init_pose, settings.seed));
      }
      search::Generation g = generator.GenerateForFile(song_path, settings, initial.get());
      if (!out.empty()) search::WriteGeneration(out, song_path, settings, &g, generator);
      provenance = search::ProvenanceJson(g, generator, settings, song_path, out).dump();
      dance = std::move(g.dance.motion);
    }
    return py::make_tuple(py::cast(std::move(dance)), JsonToPython(provenance));
  }

  std::string folder() const { return index_->folder; }

 private:
  const search::Generator& GeneratorFor(std::uint64_t seed) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<search::Generator>& g = generators_[seed];
    if (!g) {
      search::RetrieverSettings r = retriever_;
      r.seed = static_cast<std::uint32_t>(seed);
      g = std::make_unique<search::Generator>(index_, r);
    }
    return *g;
  }

  search::RetrieverSettings retriever_;
  std::shared_ptr<const storage::DatabaseIndex> index_;
  std::mutex mutex_;
  std::map<std::uint64_t, std::unique_ptr<search::Generator>> generators_;
};

constexpr const char* kIndexDoc = R"(Builds a dance database from motion + music (`choreo index`).

corpus: an AIST++ layout folder (motions/*.pkl, music/), the base of a manifest's relative
    paths, or a .csv manifest. out: the database folder to write.
progress: a callable(phase, done, total), called from the indexing threads (with the GIL).
threads: as -j (None or 0: all hardware threads).
Settings, as the CLI's options with '_' for '-': music, manifest, split ('train', 'val', 'test',
'all'), clusters, pca, seed, iterations, sample, epsilon, aist_tempo_hints, strict,
shard_frames, gzip, cache (False = --no-cache), cqt ('full-rate', 'librosa').
Returns the build summary as a dict. Raises ValueError for a bad setting or corpus.)";

constexpr const char* kGenerateDoc = R"(Makes a dance for a song (`choreo generate`).

song: an audio file. init_pose: 'FILE[:FRAME]' or 'random'. output: also write the motion
(.bvh, .pkl, .npz, .h5, .gltf, .glb) and OUT.<ext>.provenance.json as the CLI does. paper: start from the paper's
method (other settings apply on top). threads: as -j.
Settings, as the CLI's options with '_' for '-' and a --no-X flag as X=False: n_music, lambda_,
beam, seed, min_stretch, max_stretch, blend, tempo_weight, fitting_candidates, max_music,
stretch_weight, beat_multiples, half_time, seam ('inertialize', 'blend'), seam_half_life,
floor_radius, floor_pull, half_time_accent, foot_lock, foot_lock_speed, foot_lock_height, foot_lock_release.
Returns (motion, provenance): a choreo.Motion and the provenance JSON as a dict.)";

}  // namespace

void BindDatabase(py::module_& m) {
  m.def("index", &Index, kIndexDoc, py::arg("corpus"), py::arg("out"),
        py::arg("progress") = py::none(), py::arg("threads") = py::none());
  py::class_<Database>(m, "Database", "A dance database folder written by choreo.index.")
      .def(py::init<const py::object&, const std::string&>(), py::arg("path"),
           py::arg("retriever") = "auto",
           "Opens the database at `path` (checking every shard's checksum). retriever: 'auto', "
           "'exact' or 'flann', as --retriever.")
      .def_property_readonly("path", &Database::folder)
      .def("info", &Database::Info,
           "The database's description as `choreo info DB --json` prints it (a dict).")
      .def("generate", &Database::Generate, kGenerateDoc, py::arg("song"), py::kw_only(),
           py::arg("init_pose") = py::none(), py::arg("output") = py::none(),
           py::arg("paper") = false, py::arg("threads") = py::none());
}

}  // namespace choreo::python
