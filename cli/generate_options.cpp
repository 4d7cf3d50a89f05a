#include "cli/generate_options.h"

#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::cli {

std::shared_ptr<GenerateSettingsOptions> AddGenerateSettings(CLI::App* command) {
  auto o = std::make_shared<GenerateSettingsOptions>();
  search::GenerateSettings& s = o->settings;
  command->add_option("database", o->database, "Dance database folder (choreo index)")->required();
  command->add_option("--n-music", s.n_music, "Closest music pieces whose dances are candidates")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--lambda", s.dp.lambda, "Weight of the music term against the pose term")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--beam", s.dp.beam, "Predecessors per DP state (0 = exact: all of them)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--seed", s.seed, "Seed of the music index and of --init-pose random")
      ->capture_default_str();
  command->add_option("--min-stretch", s.dp.min_stretch, "Least beat length / segment length")
      ->capture_default_str();
  command->add_option("--max-stretch", s.dp.max_stretch, "Largest beat length / segment length")
      ->capture_default_str();
  command->add_flag(
      "--no-blend", [&s](std::int64_t) { s.synthesis.blend = false; },
      "Do not blend transitions at seams");
  command
      ->add_option("--retriever", o->retriever,
                   "Music retrieval: exact scan, FLANN index, or auto (FLANN for large "
                   "databases)")
      ->check(CLI::IsMember({"auto", "exact", "flann"}))
      ->capture_default_str();
  return o;
}

search::GenerateSettings GenerateSettingsOptions::Resolve() const {
  settings.Validate();
  return settings;
}

search::RetrieverSettings GenerateSettingsOptions::Retriever() const {
  search::RetrieverSettings r;
  r.kind = retriever == "exact"   ? search::RetrieverSettings::Kind::kExact
           : retriever == "flann" ? search::RetrieverSettings::Kind::kFlann
                                  : search::RetrieverSettings::Kind::kAuto;
  r.seed = static_cast<std::uint32_t>(settings.seed);
  return r;
}

void CheckMotionOutput(const std::string& path) {
  const std::string extension = storage::LowerExtension(path);
  Require(extension == "bvh" || extension == "pkl" || extension == "npz" || extension == "h5",
          ErrorKind::kUsage, path + ": the output must be a .bvh, .pkl, .npz or .h5 motion file");
  storage::EnsureParentFolder(path);
}

}  // namespace choreo::cli
