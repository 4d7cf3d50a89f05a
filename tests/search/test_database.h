// A synthetic corpus and its database for the search tests, made once and shared by every test
// process (ctest runs each test on its own, two at a time): built under a file lock in the test
// scratch area, reused while it exists.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "search/generator.h"
#include "storage/dance_database.h"

namespace choreo::search::testdata {

struct TestDatabase {
  std::string corpus;                 // the synthetic corpus (AIST++ layout)
  std::string database;               // built from its training split
  std::vector<std::string> held_out;  // music files of the val and test songs (not in the db)
  std::vector<std::string> trained;   // music files of the training songs
  std::shared_ptr<const storage::DatabaseIndex> index;
};

// 40 songs (4 per style), 2 dances of 12 s per song, K = 16 clusters.
const TestDatabase& SharedDatabase();

// A generator over SharedDatabase()'s index, made once per process.
const Generator& SharedGenerator();

// A small database that does not depend on the dance synthesizer (synth): one click-track
// song per entry of `bpms` (indexer test data: a click on every beat over a chord, pitch by
// song) with `dances_per_song` smooth sinusoidal dances of `seconds` each, K = 8 clusters.
// Built under `dir` (a test's scratch folder) in the calling process.
struct ClickDatabase {
  std::string corpus;
  std::string database;
  std::vector<std::string> songs;  // the music files, one per bpm
  std::shared_ptr<const storage::DatabaseIndex> index;
};
ClickDatabase MakeClickDatabase(const std::string& dir, const std::vector<double>& bpms,
                                int dances_per_song = 2, double seconds = 8.0);

// The style code of a synthetic song file: "mBR3.wav" -> "BR".
std::string StyleOf(const std::string& music_file);

}  // namespace choreo::search::testdata
