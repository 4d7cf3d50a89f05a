// Options `choreo generate`, `choreo batch` and `choreo bench` share: how a dance is made.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "search/generator.h"
#include "search/retriever.h"

namespace choreo::cli {

struct GenerateSettingsOptions {
  std::string database;  // the DB positional
  search::GenerateSettings settings;
  std::string retriever = "auto";

  // The settings, checked (Error(kUsage) names the option).
  search::GenerateSettings Resolve() const;
  search::RetrieverSettings Retriever() const;
};

// Adds the DB positional and --n-music, --lambda, --beam, --seed, --min-stretch,
// --max-stretch, --no-blend, --retriever to `command`.
std::shared_ptr<GenerateSettingsOptions> AddGenerateSettings(CLI::App* command);

// Throws Error(kUsage) unless `path` ends in .bvh, .pkl, .npz or .h5, and Error(kIo) if its
// folder cannot be made or written.
void CheckMotionOutput(const std::string& path);

}  // namespace choreo::cli
