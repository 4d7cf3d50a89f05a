#include "storage/database_settings.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace choreo::storage {
namespace {

using nlohmann::json;

// Reads one key of a settings object, keeping the default when the key is absent.
class SettingsReader {
 public:
  SettingsReader(const json& object, std::string where)
      : object_(object), where_(std::move(where)) {}

  void Read(const char* key, std::string* out) const {
    if (const json* v = Find(key)) {
      Expect(v->is_string(), key, "a string");
      *out = v->get<std::string>();
    }
  }
  void Read(const char* key, bool* out) const {
    if (const json* v = Find(key)) {
      Expect(v->is_boolean(), key, "true or false");
      *out = v->get<bool>();
    }
  }
  // A finite number above `min` (exclusive).
  void Read(const char* key, double* out, double above) const {
    if (const json* v = Find(key)) {
      Expect(v->is_number() && std::isfinite(v->get<double>()) && v->get<double>() > above, key,
             "a number above " + Number(above));
      *out = v->get<double>();
    }
  }
  // An integer in [min, max].
  template <typename Int>
  void Read(const char* key, Int* out, std::int64_t min,
            std::int64_t max = std::numeric_limits<Int>::max()) const {
    if (const json* v = Find(key)) {
      const bool in_range = (v->is_number_integer() || v->is_number_unsigned()) &&
                            (v->is_number_unsigned() ? v->get<std::uint64_t>() <= std::uint64_t(max)
                                                     : v->get<std::int64_t>() <= max) &&
                            (v->is_number_unsigned() || v->get<std::int64_t>() >= min);
      Expect(in_range, key, "an integer in " + std::to_string(min) + ".." + std::to_string(max));
      *out = v->is_number_unsigned() ? static_cast<Int>(v->get<std::uint64_t>())
                                     : static_cast<Int>(v->get<std::int64_t>());
    }
  }
  [[noreturn]] void Fail(const char* key, const std::string& what) const {
    throw Error(ErrorKind::kFormat, where_ + "." + key + ": " + what);
  }

 private:
  const json* Find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() || it->is_null() ? nullptr : &*it;
  }
  void Expect(bool ok, const char* key, const std::string& expected) const {
    if (!ok) Fail(key, "expected " + expected + ", got " + object_.at(key).dump());
  }
  static std::string Number(double value) {
    json j = value;
    return j.dump();
  }

  const json& object_;
  std::string where_;
};

}  // namespace

json DatabaseSettingsJson(const DatabaseSettings& s) {
  return {{"settings_version", s.settings_version},
          {"choreo_version", s.choreo_version},
          {"fps", s.fps},
          {"hop", s.hop},
          {"sample_rate", s.sample_rate},
          {"feature_dim", s.feature_dim},
          {"features", "onset_strength(1) mfcc(20) chroma_cens(12) onset_peak(1)"},
          {"pca_dim", s.codebook.pca_dim},
          {"clusters", s.codebook.clusters},
          {"seed", s.codebook.seed},
          {"max_iterations", s.codebook.max_iterations},
          {"sample_limit", s.codebook.sample_limit},
          {"pdf_epsilon", s.pdf_epsilon},
          {"aist_tempo_hints", s.aist_tempo_hints},
          {"default_start_bpm", s.default_start_bpm},
          {"chroma_cqt", audio::CqtAlgorithmName(s.chroma_cqt)},
          {"segments", "beat to beat; a segment's last frame is the next one's first"},
          {"segment_histogram_frames", "[first_frame, last_frame)"},
          {"quaternion_order", "w x y z"},
          {"shard_frames", s.shard_frames},
          {"gzip_level", s.gzip_level},
          {"corpus",
           {{"layout", s.corpus.layout},
            {"folder", s.corpus.folder},
            {"manifest", s.corpus.manifest},
            {"music_folder", s.corpus.music_folder},
            {"split", s.corpus.split}}}};
}

DatabaseSettings ParseDatabaseSettings(const json& settings, const std::string& manifest_path) {
  const std::string where = manifest_path + ": settings";
  Require(settings.is_object(), ErrorKind::kFormat, where + " is not an object");
  const SettingsReader in(settings, where);
  DatabaseSettings s;
  in.Read("settings_version", &s.settings_version, 1);
  Require(s.settings_version <= kDatabaseSettingsVersion, ErrorKind::kSchemaMismatch,
          where + ".settings_version " + std::to_string(s.settings_version) +
              " is newer than this choreo reads (" + std::to_string(kDatabaseSettingsVersion) +
              ")");
  in.Read("choreo_version", &s.choreo_version);
  in.Read("fps", &s.fps, 0.0);
  in.Read("hop", &s.hop, 1);
  s.sample_rate = s.fps * s.hop;
  in.Read("sample_rate", &s.sample_rate, 0.0);
  if (std::abs(s.sample_rate - s.fps * s.hop) > 1e-6 * s.sample_rate) {
    in.Fail("sample_rate", "is not fps x hop (" + std::to_string(s.fps * s.hop) + ")");
  }
  in.Read("feature_dim", &s.feature_dim, 1);
  in.Read("pca_dim", &s.codebook.pca_dim, 1, s.feature_dim);
  in.Read("clusters", &s.codebook.clusters, 2, 65535);
  in.Read("seed", &s.codebook.seed, 0);
  in.Read("max_iterations", &s.codebook.max_iterations, 1);
  in.Read("sample_limit", &s.codebook.sample_limit, 0);
  in.Read("pdf_epsilon", &s.pdf_epsilon, 0.0);
  in.Read("aist_tempo_hints", &s.aist_tempo_hints);
  in.Read("default_start_bpm", &s.default_start_bpm, 0.0);
  std::string cqt = audio::CqtAlgorithmName(s.chroma_cqt);
  in.Read("chroma_cqt", &cqt);
  try {
    s.chroma_cqt = audio::ParseCqtAlgorithm(cqt);
  } catch (const Error& e) {
    in.Fail("chroma_cqt", e.what());
  }
  in.Read("shard_frames", &s.shard_frames, 0);
  in.Read("gzip_level", &s.gzip_level, 0, 9);
  if (const auto corpus = settings.find("corpus"); corpus != settings.end() && !corpus->is_null()) {
    if (!corpus->is_object()) in.Fail("corpus", "expected an object, got " + corpus->dump());
    const SettingsReader c(*corpus, where + ".corpus");
    c.Read("layout", &s.corpus.layout);
    c.Read("folder", &s.corpus.folder);
    c.Read("manifest", &s.corpus.manifest);
    c.Read("music_folder", &s.corpus.music_folder);
    c.Read("split", &s.corpus.split);
  }
  return s;
}

}  // namespace choreo::storage
