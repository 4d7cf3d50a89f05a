// The motions of an evaluation set (docs/eval.md): what `choreo eval --pred/--gt PATH...` names,
// expanded into one entry per motion. A PATH is a motion file, a folder of them (an AIST++ corpus
// folder holding motions/ is read from there and honours its ignore_list.txt), or a choreo
// database (its tracks).
//
// eval/ sits on core (the metrics) and storage (the files) only: it scores motions that exist,
// whoever made them, so it sits beside indexer/ and search/, and the CLI and the quality
// benchmark (bench/quality, which generates through search/) both use it.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "storage/dance_database.h"

namespace choreo::eval {

// One motion to evaluate: a motion file, or a track of a choreo database.
struct MotionEntry {
  std::string name;      // in messages and the report: the file, or "DB:track"
  std::string sequence;  // the sequence name: file stem or track name
  std::string file;      // the motion file; empty for a database track
  std::shared_ptr<const storage::DatabaseIndex> database;
  int track = -1;
  std::string provenance;  // sidecar JSON of a generated dance, if there is one
  std::string music;       // the audio file its beats come from (empty: none / stored beats)
};

// The provenance JSON `choreo generate` writes beside `motion_file` (docs/search.md): the first
// of STEM.json, FILE.json, FILE.provenance.json (storage/provenance.h) that exists; ""
// when none does.
std::string FindProvenance(const std::string& motion_file);

// AIST++'s ignore_list.txt (sequences with bad motion) of a corpus folder: in `dir` itself, or
// in its parent when `dir` is the corpus's motions/ folder. Empty when there is none.
std::set<std::string> IgnoreList(const std::string& dir);

// A motion file, with its provenance if it has one.
MotionEntry FileEntry(const std::string& file);

// Every track of a database (opened once, shared by the entries).
std::vector<MotionEntry> DatabaseEntries(const std::string& folder);

// Expands PATHs (see the top of this file) in order; folders in file-name order. `option` names
// the command-line option in errors (kNotFound, kUsage for a non-motion file, kInvalidInput for
// an empty folder or set). Skipped ignore-listed sequences are reported in `notes`.
std::vector<MotionEntry> ExpandPaths(const std::vector<std::string>& paths, const char* option,
                                     std::vector<std::string>& notes);

}  // namespace choreo::eval
