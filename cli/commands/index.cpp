// choreo index CORPUS -o DB [--music DIR] [--manifest FILE.csv] [--split S] [--clusters K]
// [--pca D] [--aist-tempo-hints] [--cqt ALG] [--strict] [-j N]: build a dance database
// (docs/indexer.md).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command.h"
#include "cli/progress_bar.h"
#include "core/communicator.h"
#include "core/error.h"
#include "indexer/index_builder.h"
#include "storage/file_util.h"

namespace choreo::cli {
namespace {

std::string Bytes(std::uint64_t bytes) {
  char text[32];
  if (bytes >= (1ull << 30)) {
    std::snprintf(text, sizeof text, "%.2f GB", bytes / double(1ull << 30));
  } else if (bytes >= (1ull << 20)) {
    std::snprintf(text, sizeof text, "%.1f MB", bytes / double(1ull << 20));
  } else {
    std::snprintf(text, sizeof text, "%.1f kB", bytes / 1024.0);
  }
  return text;
}

void PrintSummary(const indexer::IndexSettings& settings, const indexer::IndexSummary& s) {
  std::printf("indexed %d tracks (%.2f h of motion, %lld frames) to %d music pieces into %s\n",
              s.tracks, s.motion_hours, static_cast<long long>(s.frames), s.music,
              settings.output.c_str());
  std::printf("  %d segments, %d clusters (PCA %d), %d shards, %s\n", s.segments,
              settings.codebook.clusters, settings.codebook.pca_dim, s.shards,
              Bytes(s.database_bytes).c_str());
  std::printf(
      "  pass 1   %6.2f s (CPU %6.2f s)  music: %d analysed, %d cached; motions: %d read, "
      "%d cached\n",
      s.pass1_seconds, s.pass1_cpu, s.music_analysed, s.music_cached, s.motions_read,
      s.motions_cached);
  std::printf("  codebook %6.2f s (CPU %6.2f s)  %zu frames, %d Lloyd iterations%s\n",
              s.codebook_seconds, s.codebook_cpu, s.fit.frames_used, s.fit.iterations,
              s.fit.converged ? ", converged" : "");
  std::printf(
      "  pass 2   %6.2f s (CPU %6.2f s)  %d shards written, %d kept from an earlier build\n",
      s.pass2_seconds, s.pass2_cpu, s.shards - s.shards_reused, s.shards_reused);
  if (s.ignored > 0) std::printf("  %d sequences skipped by ignore_list.txt\n", s.ignored);
  if (s.outside_split > 0) {
    std::printf("  %d sequences outside --split %s\n", s.outside_split,
                settings.corpus.split.c_str());
  }
  if (s.trimmed > 0) {
    std::printf("  %d tracks trimmed: music and motion lengths differ by more than a second\n",
                s.trimmed);
  }
  if (!s.problems.empty()) {
    std::printf("  %zu problem%s (skipped; --strict makes them fatal):\n", s.problems.size(),
                s.problems.size() == 1 ? "" : "s");
    for (const indexer::Problem& p : s.problems) std::printf("    %s\n", p.ToString().c_str());
  }
}

void SetupIndex(CLI::App* command) {
  auto settings = std::make_shared<indexer::IndexSettings>();
  auto common = AddCommonOptions(command);
  command->add_option("CORPUS", settings->corpus.corpus,
                      "Corpus folder: AIST++ layout (motions/*.pkl, music/), or the base of a "
                      "manifest's relative paths (a .csv here is taken as --manifest)");
  command->add_option("-o,--output", settings->output, "Database folder to write")->required();
  command->add_option("--music", settings->corpus.music_folder,
                      "AIST++ layout: folder of mXXN.wav music (default CORPUS/music)");
  command->add_option("--manifest", settings->corpus.manifest,
                      "CSV of motion file, music file[, name[, genre]] per line, for any corpus");
  command->add_option("--split", settings->corpus.split, "AIST++ split: train, val, test or all")
      ->check(CLI::IsMember({"train", "val", "test", "all"}))
      ->capture_default_str();
  command->add_option("--clusters", settings->codebook.clusters, "Codebook size K (2..65535)")
      ->capture_default_str();
  command->add_option("--pca", settings->codebook.pca_dim, "PCA dimensions D (1..34)")
      ->capture_default_str();
  command->add_option("--seed", settings->codebook.seed, "k-means++ seed")->capture_default_str();
  command->add_option("--iterations", settings->codebook.max_iterations, "Lloyd iterations at most")
      ->capture_default_str();
  command
      ->add_option("--sample", settings->codebook.sample_limit,
                   "Fit the codebook on a seeded sample of at most this many frames (0 = all)")
      ->capture_default_str();
  command
      ->add_option("--epsilon", settings->pdf_epsilon,
                   "Added to every label count of a PDF before normalising")
      ->capture_default_str();
  command->add_flag("--aist-tempo-hints", settings->aist_tempo_hints,
                    "Start BPM of beat tracking from the AIST++ music id, as FACT computed it");
  command->add_flag("--strict", settings->strict, "Any corpus problem is fatal");
  command->add_option("--shard-frames", settings->shard_frames, "Motion frames per shard")
      ->capture_default_str();
  command
      ->add_option("--gzip", settings->gzip_level,
                   "Deflate level of the per-frame datasets (0 = none, fastest)")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  auto cqt = std::make_shared<std::string>("full-rate");
  command
      ->add_option("--cqt", *cqt,
                   "CQT for the chroma features: full-rate (fast) or librosa (its exact "
                   "octave-by-octave algorithm); songs are analysed the same way at generation")
      ->check(CLI::IsMember(audio::CqtAlgorithmNames()))
      ->capture_default_str();
  auto no_cache_flag = std::make_shared<bool>(false);
  command->add_flag("--no-cache", *no_cache_flag,
                    "Do not read or write DB/.cache (pass-1 results)");
  command->callback([settings, common, no_cache_flag, cqt] {
    CommandScope scope(*common);
    indexer::IndexSettings s = *settings;
    s.use_cache = !*no_cache_flag;
    s.cqt = audio::ParseCqtAlgorithm(*cqt);
    if (s.corpus.manifest.empty() && storage::LowerExtension(s.corpus.corpus) == "csv") {
      s.corpus.manifest = s.corpus.corpus;
      s.corpus.corpus.clear();
    }
    Require(!s.corpus.corpus.empty() || !s.corpus.manifest.empty(), ErrorKind::kUsage,
            "index: give a CORPUS folder or --manifest FILE.csv");
    const bool speaks = World().rank() == 0;  // one voice per MPI job
    ProgressBar bar(!common->quiet && speaks);
    const indexer::IndexSummary summary = indexer::BuildDatabase(s, bar);
    if (speaks) PrintSummary(s, summary);
  });
}

}  // namespace

CHOREO_REGISTER_COMMAND("index", "Build a dance database from motion + music", 20, SetupIndex);

}  // namespace choreo::cli
