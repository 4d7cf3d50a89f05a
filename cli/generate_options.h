// Options `choreo generate`, `choreo batch` and `choreo bench` share: how a dance is made.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "search/generator.h"
#include "search/retriever.h"

namespace choreo::cli {

struct GenerateSettingsOptions {
  std::string database;  // the DB positional
  search::GenerateSettings settings;
  std::string retriever = "auto";
  std::string seam = "inertialize";
  bool paper = false;  // --paper: start from search::PaperSettings()
  // Copies each option the user gave from `given` into the settings (so --paper keeps them).
  std::vector<std::function<void(const GenerateSettingsOptions& given, search::GenerateSettings*)>>
      overrides;

  // The settings, checked (Error(kUsage) names the option).
  search::GenerateSettings Resolve() const;
  search::RetrieverSettings Retriever() const;
};

// Adds the DB positional and --n-music, --lambda, --beam, --seed, --min-stretch, --max-stretch,
// --no-blend, --retriever and the settings of docs/architecture.md, "Beyond the paper"
// (--tempo-weight, --fitting-candidates, --max-music, --stretch-weight, --no-beat-multiples,
// --seam, --seam-half-life, --floor-radius, --floor-pull, --half-time-accent) to `command`; with
// `paper_flag`, also --paper (the paper's method, any other option given on top of it).
std::shared_ptr<GenerateSettingsOptions> AddGenerateSettings(CLI::App* command,
                                                             bool paper_flag = false);

// Throws Error(kUsage) unless `path` ends in .bvh, .pkl, .npz or .h5, and Error(kIo) if its
// folder cannot be made or written.
void CheckMotionOutput(const std::string& path);

}  // namespace choreo::cli
