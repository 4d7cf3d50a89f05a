// choreo info PATH [--json]: what a file holds. Each kind of PATH has a describer in kDescribers;
// the first that accepts PATH prints it. Motion files (.pkl .npz .bvh .h5): frames, frame rate,
// duration, joints, value ranges, and warnings for NaN, non-unit quaternions and bone lengths that
// differ from choreo's skeleton (docs/motion.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/argument_checks.h"
#include "cli/command.h"
#include "cli/commands/info_database.h"
#include "core/error.h"
#include "core/motion/motion_summary.h"
#include "storage/database_schema.h"
#include "storage/motion_io.h"

namespace choreo::cli {
namespace {

struct InfoOptions {
  std::string path;
  bool json = false;
  double input_fps = 0.0;
};

using Json = nlohmann::ordered_json;

Json RangeJson(const motion::Range& r) {
  return Json::array({r.min, r.max});
}

void DescribeMotionFile(const InfoOptions& options) {
  storage::MotionReadOptions read;
  read.fps = options.input_fps;
  const storage::MotionFileDetails details = storage::InspectMotionFile(options.path, read);
  const motion::MotionSummary s = motion::Summarize(details.motion, details.bone_lengths);
  std::vector<std::string> warnings = s.warnings;
  int largest = 1;  // the largest joint angle below the root
  for (int j = 2; j < motion::kJointCount; ++j) {
    if (s.max_angle[j] > s.max_angle[largest]) largest = j;
  }
  if (options.json) {
    Json out;
    out["file"] = options.path;
    out["format"] = details.format;
    out["frames"] = s.frames;
    out["fps"] = s.fps;
    out["fps_from_file"] = details.fps_from_file;
    out["duration_s"] = s.duration_seconds;
    out["joints"] = motion::kJointCount;
    out["root_x_m"] = RangeJson(s.root[0]);
    out["root_y_m"] = RangeJson(s.root[1]);
    out["root_z_m"] = RangeJson(s.root[2]);
    out["joint_height_m"] = RangeJson(s.joint_height);
    out["max_root_speed_m_s"] = s.max_root_speed;
    Json angles = Json::object();
    for (int j = 0; j < motion::kJointCount; ++j) {
      angles[std::string(motion::JointNames()[j])] = s.max_angle[j];
    }
    out["max_joint_angle_rad"] = angles;
    out["quaternion_norm"] = RangeJson(s.quaternion_norm);
    out["notes"] = details.notes;
    out["attributes"] = details.attributes;
    out["warnings"] = warnings;
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("%s: %s\n", options.path.c_str(), details.format.c_str());
  std::printf("  frames        %d\n", s.frames);
  std::printf("  frame rate    %g fps%s\n", s.fps,
              details.fps_from_file ? "" : " (assumed: the format does not store it)");
  std::printf("  duration      %.3f s\n", s.duration_seconds);
  std::printf("  joints        %d (SMPL, AIST++ order: %s, %s, ... %s)\n", motion::kJointCount,
              std::string(motion::JointNames()[0]).c_str(),
              std::string(motion::JointNames()[1]).c_str(),
              std::string(motion::JointNames()[motion::kJointCount - 1]).c_str());
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    std::printf("  root %s        %.3f .. %.3f m\n", axes[k], s.root[k].min, s.root[k].max);
  }
  std::printf("  joint heights %.3f .. %.3f m (y, forward kinematics)\n", s.joint_height.min,
              s.joint_height.max);
  std::printf("  root speed    up to %.2f m/s\n", s.max_root_speed);
  std::printf("  joint angles  up to %.1f deg (%s); root orientation up to %.1f deg\n",
              s.max_angle[largest] * 180 / M_PI, std::string(motion::JointNames()[largest]).c_str(),
              s.max_angle[0] * 180 / M_PI);
  std::printf("  |quaternion|  %.6f .. %.6f\n", s.quaternion_norm.min, s.quaternion_norm.max);
  for (const auto& [name, value] : details.attributes) {
    std::printf("  %-13s %s\n", name.c_str(), value.c_str());
  }
  for (const std::string& note : details.notes) std::printf("  note: %s\n", note.c_str());
  for (const std::string& warning : warnings) std::printf("  warning: %s\n", warning.c_str());
}

// What `choreo info` can describe, tried in order. (The database folder describer joins here.)
struct Describer {
  bool (*accepts)(const std::string& path);
  void (*describe)(const InfoOptions& options);
};

bool IsMotionPath(const std::string& path) {
  std::error_code ec;
  return storage::IsMotionFile(path) && !std::filesystem::is_directory(path, ec);
}

const Describer kDescribers[] = {
    {IsMotionPath, DescribeMotionFile},
    {IsDatabaseFolder, [](const InfoOptions& o) { DescribeDatabase(o.path, o.json); }},
};

void RunInfo(const InfoOptions& options) {
  for (const Describer& d : kDescribers) {
    if (d.accepts(options.path)) return d.describe(options);
  }
  std::error_code ec;
  Require(std::filesystem::exists(options.path, ec), ErrorKind::kNotFound,
          options.path + ": no such file or folder");
  Require(!std::filesystem::is_directory(options.path, ec), ErrorKind::kFormat,
          options.path + ": a folder without a " + storage::schema::kManifestFile +
              ", so not a dance database (choreo info describes motion files and databases)");
  throw Error(ErrorKind::kFormat, options.path +
                                      ": choreo info does not know this kind of file (motion "
                                      "files: .pkl, .npz, .bvh, .h5; dance database folders)");
}

void SetupInfo(CLI::App* command) {
  auto options = std::make_shared<InfoOptions>();
  auto common = AddCommonOptions(command);
  command
      ->add_option("PATH", options->path,
                   "A motion file (.pkl, .npz, .bvh, .h5) or a dance database folder")
      ->required();
  command->add_flag("--json", options->json, "Print the description as JSON");
  command
      ->add_option("--input-fps", options->input_fps,
                   "Frame rate of a file that does not state one (.pkl; default 60)")
      ->check(FrameRate());
  command->callback([options, common] {
    CommandScope scope(*common);
    RunInfo(*options);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("info", "Describe a motion file or a dance database", 81, SetupInfo);

}  // namespace choreo::cli
