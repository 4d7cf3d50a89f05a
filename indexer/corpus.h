// Corpus discovery: which motion files to index and which music goes with each.
// (a) The AIST++ layout (storage/aist_layout.h): CORPUS/motions/*.pkl named like
//     gBR_sBM_cAll_d04_mBR0_ch01, whose 5th field is the music id; the music is MUSIC/<id>.wav
//     (MUSIC defaults to CORPUS/music); optional CORPUS/ignore_list.txt and
//     CORPUS/splits/crossmodal_{train,val,test}.txt.
// (b) A CSV manifest for any other corpus: motion file, music file, optional name and genre, one
//     pair per line; relative paths are relative to the corpus folder.
#pragma once

#include <string>
#include <vector>

#include "indexer/problems.h"

namespace choreo::indexer {

struct CorpusOptions {
  std::string corpus;         // folder; for a manifest corpus, the base of relative paths
  std::string manifest;       // CSV manifest; empty = AIST++ layout
  std::string music_folder;   // AIST++ layout only; empty = CORPUS/music
  std::string split = "all";  // AIST++ layout: train, val, test or all
};

struct MusicSource {
  std::string id;       // mBR0 (AIST++), or the music file's stem
  std::string genre;    // BR (AIST++), or the manifest's genre column
  std::string path;     // as found (openable)
  std::string display;  // relative to the corpus folder when inside it
};

struct TrackSource {
  std::string name;     // sequence name, unique
  std::string path;     // motion file (openable)
  std::string display;  // relative to the corpus folder when inside it
  int music = -1;       // index into Corpus::music
};

struct Corpus {
  std::string layout;               // "aist++" or "manifest"
  std::vector<MusicSource> music;   // sorted by id; only pieces some track uses
  std::vector<TrackSource> tracks;  // sorted by name
  Problems problems;                // found while discovering, in a fixed order
  int ignored = 0;                  // sequences skipped by ignore_list.txt
  int outside_split = 0;            // sequences skipped by --split
};

// Discovers the corpus. Throws Error for what makes discovery itself impossible (no such folder,
// a missing split file, an unreadable manifest); reports per-file trouble as problems.
Corpus DiscoverCorpus(const CorpusOptions& options);

// Splits one CSV line into fields: commas separate, double quotes quote ("" is a quote).
// Returns false for an unterminated quote.
bool SplitCsvLine(const std::string& line, std::vector<std::string>* fields);

}  // namespace choreo::indexer
