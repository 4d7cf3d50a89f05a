// choreo eval --pred PATH... --gt PATH... [--music DIR] [--mode published|corrected] [--crop N]
// [--json OUT]: FID_k, FID_g, Dist_k, Dist_g, BeatAlign, PFC and seam metrics of a predicted set
// of dances against a ground truth (docs/eval.md). The evaluation is eval/evaluation_run.h; this
// file parses the options and prints.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "cli/progress_bar.h"
#include "core/metrics/evaluation.h"
#include "eval/evaluation_run.h"
#include "storage/file_util.h"

namespace choreo::cli {
namespace {

struct EvalOptions {
  std::vector<std::string> pred;
  std::vector<std::string> gt;
  std::string music_dir;
  std::string mode = "published";
  int crop = 1200;
  std::string json_out;
};

std::string Cell(const std::optional<double>& value, int decimals) {
  if (!value) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, *value);
  return buffer;
}

void PrintTable(const metrics::EvaluationReport& r) {
  const metrics::EvaluationSettings& s = r.settings;
  std::printf("choreo eval, mode %s\n  %s\n", metrics::ToString(s.mode),
              metrics::DescribeMode(s.mode).c_str());
  const std::string crop =
      s.crop_frames > 0 ? "first " + std::to_string(s.crop_frames) + " frames" : "whole sequences";
  std::printf("  predicted: %zu motions (features: %s%s); ground truth: %zu motions (whole)\n\n",
              r.pred.motions.size(), crop.c_str(), s.zero_start ? ", zero start" : "",
              r.gt.motions.size());
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "", "FID_k", "FID_g", "Dist_k", "Dist_g",
              "BeatAlign", "PFC");
  const auto fid = [](const std::optional<metrics::FidResult>& f) {
    return f ? std::optional<double>(f->fid) : std::nullopt;
  };
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "ground truth", "-", "-",
              Cell(r.dist_k_gt, 2).c_str(), Cell(r.dist_g_gt, 2).c_str(),
              Cell(r.gt.beat_align, 4).c_str(), Cell(r.gt.pfc, 3).c_str());
  std::printf("  %-14s %9s %9s %9s %9s %10s %9s\n", "predicted", Cell(fid(r.fid_k), 2).c_str(),
              Cell(fid(r.fid_g), 2).c_str(), Cell(r.dist_k, 2).c_str(), Cell(r.dist_g, 2).c_str(),
              Cell(r.pred.beat_align, 4).c_str(), Cell(r.pred.pfc, 3).c_str());
  if (r.seams) {
    const metrics::SeamSummary& m = *r.seams;
    std::printf(
        "\n  seams: %d junctions, %.1f%% needed a transition\n"
        "    jump (largest joint step): median %.4f, max %.4f m/frame; sources median %.4f, "
        "p%g %.4f; %.1f%% of junctions above it\n"
        "    jerk: median %.1f, max %.1f m/s^3; sources median %.1f, p%g %.1f; %.1f%% above it\n",
        m.junctions, 100.0 * m.transition_share, m.jump_median, m.jump_max, m.reference_jump_median,
        m.outlier_percentile, m.reference_jump_outlier, 100.0 * m.jump_outlier_share, m.jerk_median,
        m.jerk_max, m.reference_jerk_median, m.outlier_percentile, m.reference_jerk_outlier,
        100.0 * m.jerk_outlier_share);
  }
  for (const std::string& note : r.notes) std::printf("  note: %s\n", note.c_str());
}

void RunEval(const EvalOptions& options, const CommonOptions& common) {
  eval::EvaluationRequest request;
  request.pred = options.pred;
  request.gt = options.gt;
  request.music_dir = options.music_dir;
  request.settings.mode = metrics::ParseMetricsMode(options.mode);
  request.settings.crop_frames = options.crop;
  eval::ValidateRequest(request);
  if (!options.json_out.empty()) {
    std::vector<NamedPath> inputs = {{"--music", options.music_dir}};
    for (const std::string& p : options.pred) inputs.push_back({"--pred", p});
    for (const std::string& p : options.gt) inputs.push_back({"--gt", p});
    CheckOutput(options.json_out, {"--json", {"json"}, inputs});
    storage::EnsureParentFolder(options.json_out);
  }

  ProgressBar progress(!common.quiet);
  const eval::EvaluationRun run = eval::RunEvaluation(request, progress);
  PrintTable(run.report);
  if (!options.json_out.empty()) {
    storage::WriteFileAtomically(options.json_out, eval::ReportJson(run, request).dump(1) + "\n");
    std::printf("  wrote %s\n", options.json_out.c_str());
  }
}

void SetupEval(CLI::App* command) {
  auto options = std::make_shared<EvalOptions>();
  auto common = AddCommonOptions(command);
  command
      ->add_option("--pred", options->pred,
                   "Predicted (generated) dances: motion files (.pkl .npz .bvh .h5), folders of "
                   "them, or a choreo database")
      ->required()
      ->expected(1, -1);
  command
      ->add_option("--gt", options->gt,
                   "Ground truth: motion files, folders (an AIST++ corpus folder honours its "
                   "ignore_list.txt), or a choreo database (its dances)")
      ->required()
      ->expected(1, -1);
  command->add_option("--music", options->music_dir,
                      "Folder of music for BeatAlign: <AIST++ music id>.wav (field 5 of the "
                      "sequence name) or <motion stem>.wav; also flac, ogg, opus, mp3");
  command
      ->add_option("--mode", options->mode,
                   "published: bug-compatible with AIST++/Bailando; corrected: the kinetic "
                   "acceleration term fixed")
      ->check(CLI::IsMember({"published", "corrected"}))
      ->capture_default_str();
  command
      ->add_option("--crop", options->crop,
                   "Predicted motions' FID/Dist features use their first N frames (Bailando: "
                   "1200); 0 = whole sequences")
      ->capture_default_str();
  command->add_option("--json", options->json_out,
                      "Write every number and the settings as JSON to this file");
  command->callback([options, common] {
    CommandScope scope(*common);
    RunEval(*options, *common);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("eval", "FID, Dist, BeatAlign, PFC and seam metrics of generated dances",
                        60, SetupEval);

}  // namespace choreo::cli
