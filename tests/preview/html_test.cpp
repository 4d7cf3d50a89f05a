#include "preview/html.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/base64.h"
#include "storage/file_util.h"
#include "tests/support/synthetic_media.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The text of <script ... id="ID">TEXT</script> in the page.
std::string ScriptText(const std::string& html, const std::string& id) {
  const std::string open = "id=\"" + id + "\">";
  const std::size_t start = html.find(open);
  EXPECT_NE(start, std::string::npos) << id;
  if (start == std::string::npos) return {};
  const std::size_t end = html.find("</script>", start);
  return html.substr(start + open.size(), end - start - open.size());
}

json Meta(const std::string& html) {
  return json::parse(ScriptText(html, "choreo-meta"));
}

ErrorKind KindOf(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no choreo::Error thrown";
  return ErrorKind::kInternal;
}

TEST(PreviewHtml, PageIsSelfContainedAndCarriesTheSkeleton) {
  const motion::Motion m = testing::SyntheticDance(120);
  const std::string html = BuildPreviewHtml(m, {});
  EXPECT_EQ(html.find("@CHOREO_"), std::string::npos) << "a template marker was left";
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("requestAnimationFrame"), std::string::npos) << "the player script is in";
  EXPECT_NE(html.find("#timeline"), std::string::npos) << "the style sheet is in";
  const json meta = Meta(html);
  EXPECT_EQ(meta["frames"], 120);
  EXPECT_EQ(meta["joints"], 24);
  EXPECT_EQ(meta["fps"], 60.0);
  for (int j = 0; j < 24; ++j) {
    EXPECT_EQ(meta["parents"][j], motion::JointParents()[j]);
    EXPECT_EQ(meta["names"][j], std::string(motion::JointNames()[j]));
  }
  EXPECT_EQ(meta["side"][motion::kLeftElbow], 1);
  EXPECT_EQ(meta["side"][motion::kRightKnee], -1);
  EXPECT_EQ(meta["side"][motion::kHead], 0);
  EXPECT_TRUE(meta["song"].is_null());
  EXPECT_TRUE(ScriptText(html, "choreo-song").empty());
}

TEST(PreviewHtml, MotionDataDecodesToTheForwardKinematics) {
  const motion::Motion m = testing::SyntheticDance(90);
  const motion::JointPositions fk = motion::ForwardKinematics(m);
  const std::string html = BuildPreviewHtml(m, {});
  const std::string bytes = Base64Decode(ScriptText(html, "choreo-motion"));
  const int frames = 90, others = motion::kJointCount - 1;
  ASSERT_EQ(bytes.size(), std::size_t(frames) * (12 + others * 6));
  double worst = 0.0;
  for (int f = 0; f < frames; ++f) {
    float root[3];
    std::memcpy(root, bytes.data() + 12 * f, 12);  // little-endian float32, as x86 stores them
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(root[k] - fk.Frame(f)[k]));
    for (int j = 1; j <= others; ++j) {
      for (int k = 0; k < 3; ++k) {
        std::int16_t mm;
        std::memcpy(&mm, bytes.data() + 12 * frames + 6 * ((f * others) + j - 1) + 2 * k, 2);
        const double decoded = root[k] + mm / 1000.0;
        worst = std::max(worst, std::abs(decoded - fk.Frame(f)[3 * j + k]));
      }
    }
  }
  EXPECT_LT(worst, 0.0006) << "positions must survive int16 millimetres (0.5 mm + float32 root)";
  EXPECT_GT(worst, 0.0) << "the comparison must read real data";
}

TEST(PreviewHtml, FiveMinuteDanceIsUnderFiveMegabytes) {
  const motion::Motion m = testing::SyntheticDance(18000);
  const std::string html = BuildPreviewHtml(m, {});
  std::printf("5-minute dance (18000 frames): %.2f MB of HTML without audio\n", html.size() / 1e6);
  EXPECT_LE(html.size(), 5'000'000u);
  EXPECT_GT(html.size(), 18000u * 150u) << "all frames are in";
}

TEST(PreviewHtml, TitleIsEscaped) {
  PreviewContent content;
  content.title = "<script>alert('x')</script> & co";
  const std::string html = BuildPreviewHtml(testing::SyntheticDance(10), content);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; co"),
            std::string::npos);
  EXPECT_EQ(Meta(html)["title"], content.title) << "the JSON copy survives \\u003c escaping";
}

TEST(PreviewHtml, BadMotionIsAClearError) {
  motion::Motion nan = testing::SyntheticDance(10);
  nan.root_positions[4].y() = std::nan("");
  std::string message;
  EXPECT_EQ(KindOf([&] { BuildPreviewHtml(nan, {}, "dance.pkl"); }, &message),
            ErrorKind::kInvalidInput);
  EXPECT_NE(message.find("dance.pkl"), std::string::npos) << message;
  EXPECT_NE(message.find("NaN"), std::string::npos) << message;

  motion::Motion skeleton = testing::SyntheticDance(10);
  skeleton.local_rotations.resize(10 * 22);  // a 22-joint skeleton
  EXPECT_EQ(KindOf([&] { BuildPreviewHtml(skeleton, {}, "smplx.pkl"); }, &message),
            ErrorKind::kInvalidInput);
  EXPECT_NE(message.find("smplx.pkl"), std::string::npos) << message;

  EXPECT_EQ(KindOf([&] { BuildPreviewHtml(motion::Motion{}, {}); }), ErrorKind::kInvalidInput);
}

TEST(PreviewHtml, ProvenanceSegmentsSeamsAndRescaling) {
  const std::string text = R"({
    "song": "x.wav", "unknown_key": [1, 2],
    "segments": [
      {"start_frame": 30, "end_frame": 60, "track": "a", "source_first_frame": 130,
       "source_last_frame": 160, "stretch": 1.25, "transition": false, "extra": true},
      {"start_frame": 0, "end_frame": 30, "track": "a", "source_first_frame": 100,
       "source_last_frame": 130, "stretch": 1.0, "transition": false},
      {"start_frame": 60, "end_frame": 90, "track": "b", "source_first_frame": 5,
       "source_last_frame": 40},
      {"start_frame": 90, "end_frame": 120, "track": "b", "source_first_frame": 41,
       "source_last_frame": 70, "transition": true},
      {"start_frame": 120, "track": "b", "source_first_frame": 70}
    ]})";
  const PreviewProvenance p = ParsePreviewProvenance(text, 60.0, "prov.json");
  ASSERT_EQ(p.segments.size(), 5u);
  EXPECT_EQ(p.segments[0].start_frame, 0) << "sorted by start";
  EXPECT_FALSE(p.segments[0].seam);
  EXPECT_FALSE(p.segments[1].seam) << "shares its boundary frame with the previous: continuous";
  EXPECT_DOUBLE_EQ(p.segments[1].stretch, 1.25);
  EXPECT_TRUE(p.segments[2].seam) << "another track";
  EXPECT_EQ(p.segments[2].stretch, 0.0) << "absent stretch";
  EXPECT_TRUE(p.segments[3].seam) << "a blended transition";
  EXPECT_TRUE(p.segments[3].transition);
  EXPECT_FALSE(p.segments[4].seam) << "continues the previous segment's source frames";
  EXPECT_EQ(p.segments[4].end_frame, 120) << "absent end_frame: to the next start, or itself";

  // "fps" rescales output frames (30 fps provenance for a 60 fps motion), not source frames.
  const PreviewProvenance half = ParsePreviewProvenance(
      R"({"fps": 30, "segments": [{"start_frame": 15, "end_frame": 30, "track": 7,
         "source_first_frame": 3}]})",
      60.0, "p");
  ASSERT_EQ(half.segments.size(), 1u);
  EXPECT_EQ(half.segments[0].start_frame, 30);
  EXPECT_EQ(half.segments[0].end_frame, 60);
  EXPECT_EQ(half.segments[0].source_first_frame, 3);
  EXPECT_EQ(half.segments[0].track, "track 7");

  EXPECT_EQ(ParsePreviewProvenance(R"([{"start_frame": 0}])", 60, "p").segments.size(), 1u);
}

TEST(PreviewHtml, MalformedProvenanceNamesTheFile) {
  std::string message;
  for (const char* bad : {"{not json", R"({"segs": []})", R"({"segments": [{"end_frame": 3}]})",
                          R"({"segments": [{"start_frame": "x"}]})", R"({"segments": [3]})",
                          R"({"segments": [{"start_frame": -4}]})"}) {
    EXPECT_EQ(KindOf([&] { ParsePreviewProvenance(bad, 60, "gen.json"); }, &message),
              ErrorKind::kFormat)
        << bad;
    EXPECT_NE(message.find("gen.json"), std::string::npos) << message;
  }
}

TEST(PreviewHtml, WavSongIsTranscodedToOggVorbisDeterministically) {
  const std::string dir = testing::ScratchDir();
  const std::string wav = dir + "/song.wav";
  testing::WriteSyntheticSong(wav, 6.0);
  const PreviewSong a = LoadPreviewSong(wav);
  const PreviewSong b = LoadPreviewSong(wav);
  EXPECT_TRUE(a.transcoded);
  EXPECT_EQ(a.mime, "audio/ogg");
  EXPECT_EQ(a.bytes.substr(0, 4), "OggS");
  EXPECT_EQ(a.bytes, b.bytes) << "the same song gives the same bytes";
  EXPECT_LT(a.bytes.size() * 5, fs::file_size(wav)) << "much smaller than the WAV";

  // The transcode decodes (every Ogg page CRC is checked by libvorbisfile) to the same length.
  const std::string ogg = dir + "/song.ogg";
  WriteFileAtomically(ogg, a.bytes);
  SF_INFO info{};
  SNDFILE* file = sf_open(ogg.c_str(), SFM_READ, &info);
  ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
  std::vector<float> samples(std::size_t(info.frames) * info.channels);
  const sf_count_t read = sf_readf_float(file, samples.data(), info.frames);
  sf_close(file);
  EXPECT_EQ(info.channels, 2);
  EXPECT_EQ(info.samplerate, 44100);
  EXPECT_NEAR(double(read), 6.0 * 44100, 2048);
  double energy = 0;
  for (float s : samples) energy += double(s) * s;
  EXPECT_GT(energy / samples.size(), 1e-3) << "not silence";
}

TEST(PreviewHtml, CompressedSongIsEmbeddedAsItIs) {
  const std::string dir = testing::ScratchDir();
  const std::string flac = dir + "/song.flac";
  testing::WriteSyntheticSong(flac, 2.0);
  const PreviewSong song = LoadPreviewSong(flac);
  EXPECT_FALSE(song.transcoded);
  EXPECT_EQ(song.mime, "audio/flac");
  EXPECT_EQ(song.bytes, ReadFile(flac));
  const PreviewSong wav_as_is = LoadPreviewSong(flac, /*as_is=*/true);
  EXPECT_EQ(wav_as_is.bytes, song.bytes);
}

TEST(PreviewHtml, MissingOrBrokenSongIsAClearErrorAndWritesNothing) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::SyntheticDance(30);
  PreviewOptions options;
  options.song_path = dir + "/nowhere.wav";
  std::string message;
  EXPECT_EQ(KindOf([&] { WritePreview(dir + "/out.html", m, options); }, &message),
            ErrorKind::kNotFound);
  EXPECT_NE(message.find("nowhere.wav"), std::string::npos) << message;

  WriteFileAtomically(dir + "/fake.wav", "this is not audio");
  options.song_path = dir + "/fake.wav";
  EXPECT_EQ(KindOf([&] { WritePreview(dir + "/out.html", m, options); }, &message),
            ErrorKind::kFormat);
  EXPECT_NE(message.find("fake.wav"), std::string::npos) << message;

  options.song_path.clear();
  options.provenance_path = dir + "/nowhere.json";
  EXPECT_EQ(KindOf([&] { WritePreview(dir + "/out.html", m, options); }, &message),
            ErrorKind::kNotFound);
  EXPECT_NE(message.find("nowhere.json"), std::string::npos) << message;

  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    files += entry.path().filename() != "fake.wav";
  EXPECT_EQ(files, 0) << "no output and no temporary file left";
}

TEST(PreviewHtml, WritePreviewEmbedsSongAndProvenanceBeats) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::SyntheticDance(180);
  testing::WriteSyntheticSong(dir + "/song.wav", 3.0);
  WriteFileAtomically(dir + "/prov.json", R"({"segments": [
      {"start_frame": 30, "end_frame": 60, "track": "a", "source_first_frame": 0,
       "source_last_frame": 30},
      {"start_frame": 60, "end_frame": 90, "track": "b", "source_first_frame": 0,
       "source_last_frame": 30, "transition": true}]})");
  PreviewOptions options;
  options.song_path = dir + "/song.wav";
  options.provenance_path = dir + "/prov.json";
  options.beat_seconds = std::vector<double>{0.5, 1.0, 1.5};
  const PreviewSummary s = WritePreview(dir + "/out.html", m, options);
  const std::string html = ReadFile(dir + "/out.html");
  EXPECT_EQ(s.html_bytes, html.size());
  EXPECT_EQ(s.frames, 180);
  EXPECT_EQ(s.segments, 2);
  EXPECT_EQ(s.seams, 1);
  EXPECT_EQ(s.beats, 3);
  EXPECT_TRUE(s.song_transcoded);
  const json meta = Meta(html);
  EXPECT_EQ(meta["title"], "out");
  EXPECT_EQ(meta["song"]["mime"], "audio/ogg");
  EXPECT_EQ(Base64Decode(ScriptText(html, "choreo-song")),
            LoadPreviewSong(dir + "/song.wav").bytes);
  EXPECT_EQ(meta["beats"], json({0.5, 1.0, 1.5}));
  EXPECT_EQ(meta["segments"][1]["seam"], true);
  EXPECT_EQ(meta["segments"][0]["track"], "a");

  // Without a song or given beats, the provenance's segment boundaries are the beats.
  PreviewOptions from_provenance;
  from_provenance.provenance_path = dir + "/prov.json";
  const PreviewSummary p = WritePreview(dir + "/p.html", m, from_provenance);
  EXPECT_EQ(p.beat_source, "provenance");
  EXPECT_EQ(Meta(ReadFile(dir + "/p.html"))["beats"], json({0.5, 1.0, 1.5}));
}

TEST(PreviewHtml, BeatsComeFromTheSongsAnalysis) {
  const std::string dir = testing::ScratchDir();
  testing::WriteSyntheticSong(dir + "/clicks.wav", 8.0, 0.5, 0.5);  // clicks at 0.5, 1.0, ...
  PreviewOptions options;
  options.song_path = dir + "/clicks.wav";
  const PreviewSummary s = WritePreview(dir + "/out.html", testing::SyntheticDance(480), options);
  EXPECT_EQ(s.beat_source, "song");
  const json beats = Meta(ReadFile(dir + "/out.html"))["beats"];
  ASSERT_GE(beats.size(), 10u) << beats.dump();
  int on_a_click = 0;
  for (const json& b : beats) {
    const double t = b.get<double>();
    on_a_click += std::abs(t - 0.5 * std::round(t / 0.5)) < 0.05;
  }
  EXPECT_GE(on_a_click, int(beats.size()) - 1) << beats.dump();
}

TEST(PreviewHtml, SameInputGivesTheSameBytes) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = testing::SyntheticDance(240);
  testing::WriteSyntheticSong(dir + "/song.wav", 4.0);
  PreviewOptions options;
  options.song_path = dir + "/song.wav";
  options.beat_seconds = std::vector<double>{1.0};
  options.title = "same";  // the default title is the output's name
  WritePreview(dir + "/a.html", m, options);
  WritePreview(dir + "/b.html", m, options);
  EXPECT_EQ(ReadFile(dir + "/a.html"), ReadFile(dir + "/b.html"));
}

}  // namespace
}  // namespace choreo::storage
