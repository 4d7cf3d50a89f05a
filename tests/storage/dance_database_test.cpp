#include "storage/dance_database.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "storage/checksum.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "tests/storage/database_test_data.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {
namespace fs = std::filesystem;

// Expects `f` to throw an Error of `kind` whose message names `file`.
template <typename F>
void ExpectError(F f, ErrorKind kind, const std::string& file) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST(DanceDatabase, RoundTripsTheIndexAndTheFrames) {
  const std::string db = testing::ScratchDir();
  const ManifestContent written = testdata::WriteSmallDatabase(db);
  const DatabaseIndex index = ReadDatabaseIndex(db);
  EXPECT_EQ(index.folder, db);
  EXPECT_EQ(index.settings["clusters"], 4);
  EXPECT_EQ(index.codebook.centroids, written.codebook.centroids);
  EXPECT_EQ(index.codebook.feature_scale, written.codebook.feature_scale);
  ASSERT_EQ(index.music.size(), 2u);
  EXPECT_EQ(index.music[1].id, "mPO1");
  EXPECT_EQ(index.music[0].tracks, (std::vector<int>{0, 2}));
  EXPECT_EQ(index.music[1].pdf, written.music[1].pdf);
  ASSERT_EQ(index.tracks.size(), 3u);
  ASSERT_EQ(index.shards.size(), 2u);
  EXPECT_EQ(index.tracks[2].shard, 1);
  EXPECT_EQ(index.tracks[1].name, "track1");
  EXPECT_EQ(index.tracks[1].source, "motions/track1.pkl");
  EXPECT_EQ(index.tracks[1].frame_count, 61);
  EXPECT_EQ(index.tracks[1].beat_frames, (std::vector<int>{5, 25, 45}));

  const ShardTrack expected =
      testdata::MakeTrack("track2", 130, 0, 2, index.tracks[2].first_segment, 4);
  ASSERT_EQ(int(index.segments.size()),
            index.tracks[2].first_segment + index.tracks[2].segment_count);
  for (int s = 0; s < index.tracks[2].segment_count; ++s) {
    const int g = index.tracks[2].first_segment + s;
    EXPECT_EQ(index.segments[g].track, 2);
    EXPECT_EQ(index.segments[g].first_frame, expected.segments[s].first_frame);
    EXPECT_EQ(index.segments[g].last_frame, expected.segments[s].last_frame);
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(index.SegmentHistogram(g)[k], expected.histograms[s * 4 + k]);
    for (int v = 0; v < 72; ++v) {
      EXPECT_EQ(index.SegmentFirstJoints(g)[v], expected.first_joints[s * 72 + v]);
      EXPECT_EQ(index.SegmentLastJoints(g)[v], expected.last_joints[s * 72 + v]);
    }
  }
  // Consecutive segments share a frame.
  for (int s = 1; s < index.tracks[0].segment_count; ++s) {
    EXPECT_EQ(index.segments[s].first_frame, index.segments[s - 1].last_frame);
  }

  const TrackFrames frames = ReadTrackFrames(index, 2);
  ASSERT_EQ(frames.motion.FrameCount(), 130);
  EXPECT_EQ(frames.labels, expected.labels);
  EXPECT_EQ(frames.joints, expected.joints);
  EXPECT_EQ(frames.motion.fps, 60.0);
  for (int f = 0; f < 130; f += 13) {
    EXPECT_NEAR(frames.motion.root_positions[f].x(), expected.root_positions[f * 3], 1e-7);
    const Eigen::Quaterniond& q = frames.motion.Rotation(f, 5);
    EXPECT_NEAR(q.w(), expected.rotations[(f * 24 + 5) * 4], 1e-6);
    EXPECT_NEAR(q.z(), expected.rotations[(f * 24 + 5) * 4 + 3], 1e-6);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  }
  EXPECT_NO_THROW(frames.motion.Validate("track2"));
  ExpectError([&] { ReadTrackFrames(index, 3); }, ErrorKind::kInvalidInput, db);
}

TEST(DanceDatabase, RefusesADamagedShardNamingIt) {
  const std::string db = testing::ScratchDir();
  testdata::WriteSmallDatabase(db);
  const std::string shard = db + "/shard-00001.h5";
  std::string bytes = ReadFile(shard);
  bytes[bytes.size() / 2] ^= 0x5a;  // same size, different content
  WriteFileAtomically(shard, bytes);
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kSchemaMismatch, "shard-00001.h5");
  // A quick open trusts the bytes, but still checks the size.
  DatabaseOpenOptions quick;
  quick.verify_checksums = false;
  EXPECT_NO_THROW(ReadDatabaseIndex(db, quick));
  WriteFileAtomically(shard, bytes + "x");
  ExpectError([&] { ReadDatabaseIndex(db, quick); }, ErrorKind::kSchemaMismatch, "shard-00001.h5");
  fs::remove(shard);
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kNotFound, "shard-00001.h5");
}

TEST(DanceDatabase, RefusesAnotherSchemaVersionNamingTheFile) {
  const std::string db = testing::ScratchDir();
  testdata::WriteSmallDatabase(db);
  const std::string manifest = db + "/manifest.json";
  nlohmann::json j = nlohmann::json::parse(ReadFile(manifest));
  j["schema_version"] = kDatabaseSchemaVersion + 1;
  WriteFileAtomically(manifest, j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kSchemaMismatch, "manifest.json");

  // A shard of another schema version, listed with its true size and checksum, is refused by
  // name too.
  testdata::WriteSmallDatabase(db);
  const std::string shard = db + "/shard-00000.h5";
  {
    const hid_t file = H5Fopen(shard.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t attribute = H5Aopen(file, "schema_version", H5P_DEFAULT);
    ASSERT_GE(attribute, 0);
    const std::int64_t version = 99;
    ASSERT_GE(H5Awrite(attribute, H5T_NATIVE_INT64, &version), 0);
    H5Aclose(attribute);
    H5Fclose(file);
  }
  j = nlohmann::json::parse(ReadFile(manifest));
  j["shards"][0]["bytes"] = fs::file_size(shard);
  j["shards"][0]["checksum"] = FileChecksum(shard);
  WriteFileAtomically(manifest, j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kSchemaMismatch, "shard-00000.h5");
}

TEST(DanceDatabase, NamesAMissingOrMalformedManifest) {
  const std::string db = testing::ScratchDir();
  ExpectError([&] { ReadDatabaseIndex(db + "/nope"); }, ErrorKind::kNotFound, "nope");
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kNotFound, "manifest.json");
  WriteFileAtomically(db + "/manifest.json", "{ not json");
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "manifest.json");
  WriteFileAtomically(db + "/manifest.json",
                      R"({"format": "something-else", "schema_version": 1})");
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "manifest.json");
  testdata::WriteSmallDatabase(db);
  nlohmann::json j = nlohmann::json::parse(ReadFile(db + "/manifest.json"));
  j["codebook"]["centroids"].erase(0);
  WriteFileAtomically(db + "/manifest.json", j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "manifest.json");
}

TEST(DanceDatabase, AManifestMustBeOneJsonObjectWithNothingAfterIt) {
  const std::string db = testing::ScratchDir();
  testdata::WriteSmallDatabase(db);
  const std::string manifest = db + "/manifest.json";
  const std::string good = ReadFile(manifest);
  ASSERT_NO_THROW(ReadDatabaseIndex(db));
  WriteFileAtomically(manifest, "[" + good + "]");
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "must be a JSON object");
  WriteFileAtomically(manifest, good + std::string(4096, '\0'));
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "NUL byte");
  WriteFileAtomically(manifest, good + " garbage");
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "not valid JSON");
  nlohmann::json j = nlohmann::json::parse(good);
  // The database-manifest fuzzer's finding: a "format" that is not a string threw nlohmann's
  // type_error, not choreo's error naming the file.
  j["format"] = nlohmann::json::object();
  WriteFileAtomically(manifest, j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat,
              "not a choreo dance-database manifest");
  j = nlohmann::json::parse(good);
  j["settings"]["fps"] = 0;
  WriteFileAtomically(manifest, j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "settings.fps");
  j = nlohmann::json::parse(good);
  j["settings"]["chroma_cqt"] = "bogus";
  WriteFileAtomically(manifest, j.dump());
  ExpectError([&] { ReadDatabaseIndex(db); }, ErrorKind::kFormat, "manifest.json");
}

}  // namespace
}  // namespace choreo::storage
