#include "eval/motion_set.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "storage/aist_layout.h"
#include "storage/database_schema.h"
#include "storage/motion_io.h"
#include "storage/provenance.h"

namespace choreo::eval {
namespace {
namespace fs = std::filesystem;

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::vector<fs::path> MotionFilesIn(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && storage::IsMotionFile(entry.path().string())) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The motion files of a folder (or of its motions/ subfolder), without ignore-listed ones.
void AddFolder(const std::string& path, const char* option, std::vector<MotionEntry>& out,
               std::vector<std::string>& notes) {
  fs::path dir = path;
  std::vector<fs::path> files = MotionFilesIn(dir);
  std::error_code ec;
  if (files.empty() && fs::is_directory(dir / "motions", ec)) {
    dir /= "motions";  // an AIST++ corpus folder
    files = MotionFilesIn(dir);
  }
  Require(!files.empty(), ErrorKind::kInvalidInput,
          path + ": no motion files (.pkl, .npz, .bvh, .h5) in this folder (" + option + ")");
  const std::set<std::string> ignored = IgnoreList(dir.string());
  int skipped = 0;
  for (const fs::path& file : files) {
    if (ignored.count(file.stem().string())) {
      ++skipped;
      continue;
    }
    out.push_back(FileEntry(file.string()));
  }
  if (skipped > 0) {
    notes.push_back(path + ": skipped " + std::to_string(skipped) + " sequence(s) listed in " +
                    std::string(storage::aist::kIgnoreListFile));
  }
}

}  // namespace

std::string FindProvenance(const std::string& motion_file) {
  const fs::path file(motion_file);
  const fs::path stem = file.parent_path() / file.stem();
  for (const fs::path& candidate :
       {fs::path(stem.string() + ".json"), fs::path(motion_file + ".json"),
        fs::path(storage::ProvenancePathFor(motion_file))}) {
    if (IsFile(candidate)) return candidate.string();
  }
  return {};
}

std::set<std::string> IgnoreList(const std::string& dir_name) {
  const fs::path dir(dir_name);
  std::set<std::string> names = storage::aist::ReadIgnoreList(dir.string());
  if (dir.filename() == storage::aist::kMotionsFolder) {
    names.merge(storage::aist::ReadIgnoreList(dir.parent_path().string()));
  }
  return names;
}

MotionEntry FileEntry(const std::string& file) {
  MotionEntry e;
  e.name = file;
  e.sequence = fs::path(file).stem().string();
  e.file = file;
  e.provenance = FindProvenance(file);
  return e;
}

std::vector<MotionEntry> DatabaseEntries(const std::string& folder) {
  auto database =
      std::make_shared<const storage::DatabaseIndex>(storage::ReadDatabaseIndex(folder));
  std::vector<MotionEntry> out;
  for (int t = 0; t < int(database->tracks.size()); ++t) {
    MotionEntry e;
    e.sequence = database->tracks[std::size_t(t)].name;
    e.name = folder + ":" + e.sequence;
    e.database = database;
    e.track = t;
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<MotionEntry> ExpandPaths(const std::vector<std::string>& paths, const char* option,
                                     std::vector<std::string>& notes) {
  std::vector<MotionEntry> out;
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::path p(path);
    Require(fs::exists(p, ec), ErrorKind::kNotFound,
            path + ": no such file or folder (" + std::string(option) + ")");
    if (!fs::is_directory(p, ec)) {
      Require(storage::IsMotionFile(path), ErrorKind::kUsage,
              path + ": not a motion file (" + option +
                  " takes .pkl, .npz, .bvh or .h5 files, "
                  "folders of them, or a choreo database)");
      out.push_back(FileEntry(path));
    } else if (IsFile(p / storage::schema::kManifestFile)) {
      std::vector<MotionEntry> tracks = DatabaseEntries(path);
      out.insert(out.end(), tracks.begin(), tracks.end());
    } else {
      AddFolder(path, option, out, notes);
    }
  }
  Require(!out.empty(), ErrorKind::kInvalidInput, std::string(option) + ": the set is empty");
  return out;
}

}  // namespace choreo::eval
