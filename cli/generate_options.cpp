#include "cli/generate_options.h"

#include "cli/argument_checks.h"
#include "core/error.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

using search::GenerateSettings;

// An option bound to the field `field` picks out of the settings; remembered as an override.
template <typename Field>
CLI::Option* AddSetting(CLI::App* command, GenerateSettingsOptions* o, const std::string& name,
                        Field field, const std::string& help) {
  CLI::Option* option = command->add_option(name, field(o->settings), help)->capture_default_str();
  o->overrides.push_back(
      [option, field](const GenerateSettingsOptions& given, GenerateSettings* out) {
        if (option->count() > 0) field(*out) = field(const_cast<GenerateSettings&>(given.settings));
      });
  return option;
}

// A flag that sets a bool field to `value`.
template <typename Field>
void AddSettingFlag(CLI::App* command, GenerateSettingsOptions* o, const std::string& name,
                    Field field, bool value, const std::string& help) {
  CLI::Option* option = command->add_flag(name, help);
  o->overrides.push_back(
      [option, field, value](const GenerateSettingsOptions&, GenerateSettings* out) {
        if (option->count() > 0) field(*out) = value;
      });
}

}  // namespace

std::shared_ptr<GenerateSettingsOptions> AddGenerateSettings(CLI::App* command, bool paper_flag) {
  auto o = std::make_shared<GenerateSettingsOptions>();
  GenerateSettingsOptions* p = o.get();
  command->add_option("database", o->database, "Dance database folder (choreo index)")->required();
  AddSetting(
      command, p, "--n-music", [](GenerateSettings& s) -> int& { return s.n_music; },
      "Fewest music pieces whose dances are candidates")
      ->check(Positive());
  AddSetting(
      command, p, "--lambda", [](GenerateSettings& s) -> double& { return s.dp.lambda; },
      "Weight of the music term against the pose term")
      ->check(NonNegative());
  AddSetting(
      command, p, "--beam", [](GenerateSettings& s) -> int& { return s.dp.beam; },
      "Predecessors per DP state (0 = exact: all of them)")
      ->check(NonNegative());
  AddSetting(
      command, p, "--seed", [](GenerateSettings& s) -> std::uint64_t& { return s.seed; },
      "Seed of the music index and of --init-pose random");
  AddSetting(
      command, p, "--min-stretch", [](GenerateSettings& s) -> double& { return s.dp.min_stretch; },
      "Least beat length / segment length");
  AddSetting(
      command, p, "--max-stretch", [](GenerateSettings& s) -> double& { return s.dp.max_stretch; },
      "Largest beat length / segment length");
  AddSettingFlag(
      command, p, "--no-blend", [](GenerateSettings& s) -> bool& { return s.assembly.blend; },
      false, "Do not smooth transitions at seams");
  AddSetting(
      command, p, "--tempo-weight", [](GenerateSettings& s) -> double& { return s.tempo_weight; },
      "Weight of the tempo term (log beat-length ratio) in ranking music pieces; 0: by "
      "label PDF alone");
  AddSetting(
      command, p, "--fitting-candidates",
      [](GenerateSettings& s) -> int& { return s.fitting_candidates; },
      "Take more pieces (up to --max-music) until this many segments fit the song's beat "
      "(stretch 0.8-1.25); 0: exactly --n-music pieces");
  AddSetting(
      command, p, "--max-music", [](GenerateSettings& s) -> int& { return s.max_music; },
      "Most music pieces whose dances are candidates");
  AddSetting(
      command, p, "--stretch-weight",
      [](GenerateSettings& s) -> double& { return s.dp.stretch_weight; },
      "DP cost per beat of |log stretch| (0: none, only the limits)");
  AddSettingFlag(
      command, p, "--no-beat-multiples",
      [](GenerateSettings& s) -> bool& { return s.dp.beat_multiples; }, false,
      "One source beat per song beat only (no half or double time)");
  AddSettingFlag(
      command, p, "--no-half-time", [](GenerateSettings& s) -> bool& { return s.dp.half_time; },
      false, "Beat multiples without half time (one source beat over two song beats)");
  command
      ->add_option("--seam", o->seam,
                   "Seam smoothing: inertialize (motion matching) or blend (the paper's 5+5->3)")
      ->check(CLI::IsMember({"inertialize", "blend"}))
      ->capture_default_str();
  CLI::Option* seam = command->get_option("--seam");
  o->overrides.push_back([seam](const GenerateSettingsOptions& given, GenerateSettings* out) {
    if (seam->count() > 0) {
      out->assembly.seam =
          given.seam == "blend" ? search::SeamKind::kBlend : search::SeamKind::kInertialize;
    }
  });
  AddSetting(
      command, p, "--seam-half-life",
      [](GenerateSettings& s) -> double& { return s.assembly.half_life_seconds; },
      "Seconds the inertialized offset takes to halve");
  AddSetting(
      command, p, "--floor-radius",
      [](GenerateSettings& s) -> double& { return s.assembly.floor_radius; },
      "Metres the pelvis may wander from its start before it is drawn back (0: off)");
  AddSetting(
      command, p, "--floor-pull",
      [](GenerateSettings& s) -> double& { return s.assembly.floor_pull; },
      "Fastest draw back towards the start, metres per second");
  AddSetting(
      command, p, "--half-time-accent",
      [](GenerateSettings& s) -> double& { return s.assembly.half_time_accent; },
      "How much a half-time unit slows into each song beat, 0-0.9 (0: uniform)");
  AddSettingFlag(
      command, p, "--no-foot-lock",
      [](GenerateSettings& s) -> bool& { return s.assembly.foot_lock.enabled; }, false,
      "Let seams and the floor leash move planted feet (no foot locking), and place the first "
      "segment on an initial pose by its whole body, not its feet");
  AddSetting(
      command, p, "--foot-lock-speed",
      [](GenerateSettings& s) -> double& { return s.assembly.foot_lock.max_speed; },
      "A foot slower than this (m/s, ankle or ball) near the floor counts as planted");
  AddSetting(
      command, p, "--foot-lock-height",
      [](GenerateSettings& s) -> double& { return s.assembly.foot_lock.max_height; },
      "Metres above the lowest foot joint within which a still foot counts as planted");
  AddSetting(
      command, p, "--foot-lock-release",
      [](GenerateSettings& s) -> int& { return s.assembly.foot_lock.release_frames; },
      "Frames over which a lifted foot's pin fades out");
  if (paper_flag) {
    command->add_flag("--paper", o->paper,
                      "The paper's method exactly (Table II comparisons): retrieval by label PDF "
                      "alone, one source beat per song beat, no stretch cost, 5+5->3 blends, no "
                      "floor, no foot lock; other options given apply on top");
  }
  command
      ->add_option("--retriever", o->retriever,
                   "Music retrieval: exact scan, FLANN index, or auto (FLANN for large "
                   "databases)")
      ->check(CLI::IsMember({"auto", "exact", "flann"}))
      ->capture_default_str();
  return o;
}

search::GenerateSettings GenerateSettingsOptions::Resolve() const {
  GenerateSettings resolved = paper ? search::PaperSettings() : GenerateSettings{};
  for (const auto& apply : overrides) apply(*this, &resolved);
  resolved.Validate();
  return resolved;
}

search::RetrieverSettings GenerateSettingsOptions::Retriever() const {
  search::RetrieverSettings r;
  r.kind = retriever == "exact"   ? search::RetrieverSettings::Kind::kExact
           : retriever == "flann" ? search::RetrieverSettings::Kind::kFlann
                                  : search::RetrieverSettings::Kind::kAuto;
  r.seed = static_cast<std::uint32_t>(Resolve().seed);
  return r;
}

void CheckMotionOutput(const std::string& path) {
  Require(storage::IsMotionOutputFile(path), ErrorKind::kUsage,
          path + ": the output must be a .bvh, .pkl, .npz, .h5, .gltf or .glb motion file");
  storage::EnsureParentFolder(path);
}

}  // namespace choreo::cli
