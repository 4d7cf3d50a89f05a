// The checks every command applies to its arguments before it reads or writes anything: numeric
// option ranges (CLI11 validators whose messages print numbers readably) and the output rule
// (an output is never one of the command's inputs, never inside a dance database, and has the
// extension of what the command writes). Violations are usage errors (exit 2).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace choreo::cli {

// Validators for numeric options: the value must lie in [min, max] / be above 0 / be >= 0.
// Their messages read "must be in 1..1000, got 1e-09".
CLI::Validator Between(double min, double max);
CLI::Validator Positive();
CLI::Validator NonNegative();
// Frame rates (--fps, --input-fps): 1..1000 fps.
CLI::Validator FrameRate();
// Tempi (--bpm, --start-bpm): 10..1000 BPM.
CLI::Validator Tempo();

// One input of a command: how its option is called ("MOTION", "--song") and its path.
struct NamedPath {
  std::string option;
  std::string path;
};

// What an output option may name.
struct OutputRule {
  std::string option = "-o";            // the output's option, for messages
  std::vector<std::string> extensions;  // lower case without the dot; empty: no extension rule
  std::vector<NamedPath> inputs;        // the command's inputs (files or folders)
  bool is_database = false;             // the output is itself a database folder (`index -o`)
};

// Throws Error(kUsage) naming `path` and the reason unless `path` obeys `rule`: its extension is
// one of rule.extensions; it is none of rule.inputs (the same file by device and inode when
// both exist, else the same canonical path); and no folder above it (nor it, unless
// rule.is_database) is a dance database.
void CheckOutput(const std::string& path, const OutputRule& rule);

}  // namespace choreo::cli
