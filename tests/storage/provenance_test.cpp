// storage/provenance: the one seam rule on hand-made pieces, and the typed record read back as
// written.
#include "storage/provenance.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "core/error.h"
#include "storage/file_util.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

using nlohmann::json;

ProvenancePiece Piece(int start, int end, std::string track, int first, int last,
                      int transition = -1) {
  ProvenancePiece p;
  p.start_frame = start;
  p.end_frame = end;
  p.track = std::move(track);
  p.source_first_frame = first;
  p.source_last_frame = last;
  p.transition = transition;
  return p;
}

TEST(ProvenanceSeam, ConsecutiveBeatIntervalsShareTheirBoundaryFrameInOutputAndSource) {
  // search/assembly.cpp: a continuation in the source shares the boundary frame.
  EXPECT_FALSE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 130, 160)));
  // One source frame on over a shared output frame skips a frame of the source.
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 131, 160)));
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 129, 160)));
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 20, 50)));
  // An unstated end frame is taken as a shared boundary.
  EXPECT_FALSE(IsSeam(Piece(0, -1, "a", 100, 130), Piece(30, 60, "a", 130, 160)));
  EXPECT_TRUE(IsSeam(Piece(0, -1, "a", 100, 130), Piece(30, 60, "a", 131, 160)));
}

TEST(ProvenanceSeam, FillsFollowTheirSegmentOneFrameOnInOutputAndSource) {
  // The lead-in fill ends the frame before the first beat, on the source frame before the first
  // segment's; the trailing fill starts one frame after the last beat, one source frame on.
  EXPECT_FALSE(IsSeam(Piece(0, 19, "a", 81, 99), Piece(20, 50, "a", 100, 130)));
  EXPECT_FALSE(IsSeam(Piece(20, 50, "a", 100, 130), Piece(51, 70, "a", 131, 150)));
  // A shared source frame over consecutive output frames repeats a frame: a seam.
  EXPECT_TRUE(IsSeam(Piece(20, 50, "a", 100, 130), Piece(51, 70, "a", 130, 149)));
}

TEST(ProvenanceSeam, AStatedTransitionOrAnotherTrackIsASeamWhatIsNotStatedIsNot) {
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 130, 160, 1)));
  EXPECT_FALSE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", 130, 160, 0)));
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "b", 130, 160)));
  EXPECT_TRUE(IsSeam(Piece(0, 30, "a", -1, -1), Piece(30, 60, "b", -1, -1)));
  // Unknown track (the bridge from an initial pose has none) or source frames: not a seam.
  EXPECT_FALSE(IsSeam(Piece(0, 30, "", -1, -1), Piece(30, 60, "a", 130, 160)));
  EXPECT_FALSE(IsSeam(Piece(0, 30, "a", 100, -1), Piece(30, 60, "a", 200, 230)));
  EXPECT_FALSE(IsSeam(Piece(0, 30, "a", 100, 130), Piece(30, 60, "a", -1, 160)));
  EXPECT_TRUE(IsSeam(Piece(0, 30, "", -1, -1), Piece(30, 60, "", -1, -1, 1)));
}

TEST(Provenance, TheRecordReadsBackAsWritten) {
  Provenance record;
  record.output = "out.bvh";
  record.fps = 60;
  record.frames = 120;
  record.song = "song.wav";
  record.beat_frames = {10, 40, 70};
  ProvenancePiece beat = Piece(10, 40, "gBR_sBM_cAll_d04_mBR0_ch01", 5, 35, 1);
  beat.stretch = 1.0;
  beat.music = "mBR0";
  beat.segment = 3;
  beat.source_beats = 2;
  beat.inner_source_beat = 20;
  record.segments = {beat};
  record.fills = {Piece(0, 9, "", 0, 0, 0)};
  record.settings = {{"seed", 7}};
  record.details = {{"path_cost", 1.5}, {"warnings", json::array()}};

  const std::string dir = testing::ScratchDir();
  const std::string motion = dir + "/out.bvh";
  WriteFileAtomically(motion, "motion bytes");
  WriteProvenance(ProvenancePathFor(motion), ProvenanceJson(record), motion);
  const Provenance read = ReadProvenance(ProvenancePathFor(motion));
  EXPECT_EQ(ProvenanceJson(read), ProvenanceJson(record));
  EXPECT_EQ(read.segments.at(0).music, "mBR0");
  EXPECT_EQ(read.segments.at(0).inner_source_beat, 20);
  EXPECT_EQ(read.fills.at(0).track, "");
  EXPECT_EQ(read.output_bytes, 12u);
  EXPECT_TRUE(OutputFileMatches(read, motion));
  WriteFileAtomically(motion, "motion bytez");
  EXPECT_FALSE(OutputFileMatches(read, motion)) << "same size, other bytes";
  EXPECT_FALSE(OutputFileMatches(Provenance{}, motion)) << "no output_file recorded";
  const std::string preview = dir + "/out.html";
  WriteFileAtomically(preview, "<html></html>");
  EXPECT_FALSE(PreviewFileMatches(read, preview)) << "no preview_file recorded";
  RecordPreviewFile(ProvenancePathFor(motion), preview);
  const Provenance with_preview = ReadProvenance(ProvenancePathFor(motion));
  EXPECT_TRUE(PreviewFileMatches(with_preview, preview));
  EXPECT_EQ(with_preview.output_checksum, read.output_checksum) << "output_file kept";
  WriteFileAtomically(preview, "<html> </html>");
  EXPECT_FALSE(PreviewFileMatches(with_preview, preview));
  EXPECT_EQ(ProvenancePathFor(dir + "/x.bvh"), dir + "/x.bvh.provenance.json");
}

TEST(Provenance, ReadsOutputFramesAtTheMotionRateAndRefusesAnotherVersion) {
  const Provenance half = ParseProvenance(
      R"({"fps": 30, "beat_frames": [15], "segments": [{"start_frame": 15, "end_frame": 30,
          "track": 7, "source_first_frame": 3, "transition": 1}]})",
      "p.json", 60.0);
  EXPECT_EQ(half.segments.at(0).start_frame, 30);
  EXPECT_EQ(half.segments.at(0).end_frame, 60);
  EXPECT_EQ(half.segments.at(0).source_first_frame, 3) << "source frames are not rescaled";
  EXPECT_EQ(half.segments.at(0).track, "track 7");
  EXPECT_EQ(half.segments.at(0).transition, 1);
  EXPECT_EQ(half.beat_frames, std::vector<int>{30});
  EXPECT_EQ(ParseProvenance(R"({"fps": 30, "segments": [{"start_frame": 15}]})", "p")
                .segments.at(0)
                .start_frame,
            15)
      << "without a motion rate, frames as written";
  try {
    ParseProvenance(R"({"version": 2, "segments": []})", "new.json");
    FAIL() << "version 2 read";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kSchemaMismatch);
    EXPECT_NE(std::string(e.what()).find("new.json"), std::string::npos) << e.what();
  }
  for (const char* bad : {R"({"segments": [{"start_frame": 1, "end_frame": "x"}]})",
                          R"({"segments": [], "fills": {}})", R"({"fps": 0, "segments": []})"}) {
    try {
      ParseProvenance(bad, "bad.json");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kFormat) << bad;
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace choreo::storage
