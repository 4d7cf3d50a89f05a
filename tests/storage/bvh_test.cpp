#include "storage/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "core/util/random.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

using motion::kJointCount;

std::vector<std::vector<std::string>> Lines(const std::string& text) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (!w.empty()) lines.push_back(w);
  }
  return lines;
}

void ExpectSameMotion(const motion::Motion& a, const motion::Motion& b, double radians,
                      double metres) {
  ASSERT_EQ(a.FrameCount(), b.FrameCount());
  EXPECT_NEAR(a.fps, b.fps, 1e-9);
  for (int f = 0; f < a.FrameCount(); ++f) {
    ASSERT_LT((a.root_positions[f] - b.root_positions[f]).norm(), metres) << f;
    for (int j = 0; j < kJointCount; ++j) {
      ASSERT_LT(a.Rotation(f, j).angularDistance(b.Rotation(f, j)), radians) << f << " " << j;
    }
  }
}

TEST(Bvh, RoundTripKeepsRotationsAndRoot) {
  const motion::Motion m = testing::RandomMotion(90, 3, 3.1);
  const BvhFile back = ParseBvh(SerializeBvh(m), "memory.bvh");
  EXPECT_EQ(back.unit_scale, 1.0);
  EXPECT_TRUE(back.warnings.empty());
  ExpectSameMotion(m, back.motion, 1e-7, 2e-6);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_LT((back.offsets[j] - motion::RestOffsets()[j]).norm(), 1e-8);
  }
}

// The layout Blender's importer (io_anim_bvh/import_bvh.py) relies on: HIERARCHY first; after a
// ROOT/JOINT line, '{', then OFFSET, then CHANNELS on the next lines; 'MOTION', 'Frames: n',
// 'Frame Time: t'; then one line per frame with one value per channel.
TEST(Bvh, LayoutIsWhatBlendersImporterReads) {
  const motion::Motion m = testing::RandomMotion(5, 4);
  const std::string text = SerializeBvh(m);
  const auto lines = Lines(text);
  ASSERT_EQ(lines[0], std::vector<std::string>{"HIERARCHY"});
  EXPECT_EQ(lines[1][0], "#");  // the conventions line, which Blender skips
  EXPECT_NE(text.find("units: metres"), std::string::npos);
  EXPECT_NE(text.find("Y up"), std::string::npos);
  int channels = 0, joints = 0, end_sites = 0;
  std::size_t i = 1;
  for (; i < lines.size() && lines[i][0] != "MOTION"; ++i) {
    if (lines[i][0] == "ROOT" || lines[i][0] == "JOINT") {
      ++joints;
      ASSERT_EQ(lines[i].size(), 2u);
      EXPECT_GE(motion::FindJointAnyName(lines[i][1]), 0) << lines[i][1];
      ASSERT_EQ(lines[i + 1], std::vector<std::string>{"{"});
      ASSERT_EQ(lines[i + 2][0], "OFFSET");
      ASSERT_EQ(lines[i + 2].size(), 4u);
      ASSERT_EQ(lines[i + 3][0], "CHANNELS");
      const int count = std::stoi(lines[i + 3][1]);
      ASSERT_EQ(lines[i + 3].size(), 2u + count);
      channels += count;
    }
    if (lines[i][0] == "End") {
      ++end_sites;
      EXPECT_EQ(lines[i + 2][0], "OFFSET");
    }
  }
  EXPECT_EQ(lines[1 + 0 + 1][0], "ROOT");
  EXPECT_EQ(lines[2][1], "Pelvis");
  EXPECT_EQ(joints, kJointCount);
  EXPECT_EQ(end_sites, 5);  // head, toes, hands
  EXPECT_EQ(channels, 6 + 3 * (kJointCount - 1));
  ASSERT_LT(i + 2, lines.size());
  EXPECT_EQ(lines[i + 1], (std::vector<std::string>{"Frames:", "5"}));
  EXPECT_EQ(lines[i + 2][0] + " " + lines[i + 2][1], "Frame Time:");
  EXPECT_NEAR(std::stod(lines[i + 2][2]), 1.0 / 60, 1e-12);
  ASSERT_EQ(lines.size(), i + 3 + 5);
  for (std::size_t f = i + 3; f < lines.size(); ++f) EXPECT_EQ(int(lines[f].size()), channels);
}

TEST(Bvh, EulerCurvesStayContinuousThroughSpinsAndGimbalLock) {
  motion::Motion m;
  m.Resize(400);
  for (int f = 0; f < 400; ++f) {
    // Three turns about y at the root; a joint swinging through y = +-90 degrees (gimbal lock of
    // the ZYX order) and beyond.
    m.Rotation(f, 0) = motion::YawRotation(f * 3 * 2 * M_PI / 399) *
                       Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    m.Rotation(f, 4) = Eigen::Quaterniond(Eigen::AngleAxisd(f * 0.01, Eigen::Vector3d::UnitY())) *
                       Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  }
  m.Rotation(157, 4) = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const std::string text = SerializeBvh(m);
  const auto lines = Lines(text);
  std::vector<std::vector<double>> frames;
  for (std::size_t i = lines.size() - 400; i < lines.size(); ++i) {
    std::vector<double> values;
    for (const auto& w : lines[i]) values.push_back(std::stod(w));
    frames.push_back(values);
  }
  for (std::size_t f = 1; f < frames.size(); ++f) {
    for (std::size_t c = 3; c < frames[f].size(); ++c) {
      if (f == 157 || f == 158) continue;  // the exact lock frame may move z and x together
      ASSERT_LT(std::abs(frames[f][c] - frames[f - 1][c]), 20.0) << "frame " << f << " value " << c;
    }
  }
  ExpectSameMotion(m, ParseBvh(text, "spin.bvh").motion, 1e-7, 1e-6);
}

// Builds a BVH by hand: any channel order per joint, AIST++ names in upper case, joints listed
// children-last-first, centimetres.
std::string HandMadeBvh(const std::vector<std::string>& orders, const std::vector<double>& angles,
                        const Eigen::Vector3d& root_cm) {
  std::string text = "HIERARCHY\n";
  std::vector<int> file_order;
  std::function<void(int, int)> joint = [&](int j, int depth) {
    const std::string pad(depth * 2, ' ');
    std::string name(motion::JointNames()[j]);
    for (char& c : name) c = static_cast<char>(std::toupper(c));
    const Eigen::Vector3d o = 100.0 * motion::RestOffsets()[j];
    text += pad + (j == 0 ? "ROOT " : "JOINT ") + name + "\n" + pad + "{\n";
    text += pad + "  OFFSET " + std::to_string(o.x()) + " " + std::to_string(o.y()) + " " +
            std::to_string(o.z()) + "\n";
    text += pad + "  CHANNELS " + (j == 0 ? "6 Yposition Zposition Xposition " : "3 ");
    for (char axis : orders[j]) text += std::string(1, axis) + "rotation ";
    text += "\n";
    file_order.push_back(j);
    for (int child = kJointCount - 1; child > j; --child) {
      if (motion::JointParents()[child] == j) joint(child, depth + 1);
    }
    text += pad + "}\n";
  };
  joint(0, 0);
  text += "MOTION\nFrames: 1\nFrame Time: 0.0333333333\n";
  text += std::to_string(root_cm.y()) + " " + std::to_string(root_cm.z()) + " " +
          std::to_string(root_cm.x());
  for (int j : file_order) {
    for (int k = 0; k < 3; ++k) text += " " + std::to_string(angles[3 * j + k]);
  }
  return text + "\n";
}

TEST(Bvh, ReaderTakesAnyChannelOrderNamingAndUnits) {
  util::Random rng(5);
  const std::vector<std::string> permutations = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  std::vector<std::string> orders;
  std::vector<double> angles;
  for (int j = 0; j < kJointCount; ++j) {
    orders.push_back(permutations[rng.Bits() % 6]);
    for (int k = 0; k < 3; ++k) angles.push_back(rng.Uniform(-170, 170));
  }
  const BvhFile bvh = ParseBvh(HandMadeBvh(orders, angles, {12.5, 95.0, -40.0}), "hand.bvh");
  EXPECT_NEAR(bvh.unit_scale, 100.0, 1e-3);
  EXPECT_EQ(bvh.motion.fps, 30.0);
  EXPECT_LT((bvh.motion.root_positions[0] - Eigen::Vector3d(0.125, 0.95, -0.40)).norm(), 1e-5);
  for (int j = 0; j < kJointCount; ++j) {
    // Listed order = multiplication order.
    Eigen::Quaterniond expected = Eigen::Quaterniond::Identity();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(orders[j][k] - 'X');
      expected =
          expected * Eigen::Quaterniond(Eigen::AngleAxisd(angles[3 * j + k] * M_PI / 180, axis));
    }
    EXPECT_LT(bvh.motion.Rotation(0, j).angularDistance(expected), 1e-6) << j << " " << orders[j];
  }
}

std::string ErrorOf(const std::string& text, ErrorKind kind = ErrorKind::kFormat) {
  try {
    ParseBvh(text, "bad.bvh");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.bvh"), std::string::npos);
    return e.what();
  }
  return "no error";
}

TEST(Bvh, TruncatedFilesAreFormatErrors) {
  const std::string text = SerializeBvh(testing::RandomMotion(2, 6));
  for (std::size_t n = 0; n < text.size(); n += 7) {
    const std::string cut = text.substr(0, n);
    // A cut inside the last number can still parse (fewer digits); anything else must fail.
    if (n > text.rfind('\n', text.size() - 2)) continue;
    ASSERT_NE(ErrorOf(cut), "no error") << n;
  }
}

TEST(Bvh, HostileAndForeignFilesGiveClearErrors) {
  const std::string good = SerializeBvh(testing::RandomMotion(2, 7));
  const std::size_t frames_at = good.find("Frames: 2");
  std::string huge = good;
  huge.replace(frames_at, 9, "Frames: 999999999");
  EXPECT_NE(ErrorOf(huge).find("more than the rest of the file"), std::string::npos);
  std::string more = good;
  more.replace(frames_at, 9, "Frames: 1");
  EXPECT_NE(ErrorOf(more).find("more values"), std::string::npos);
  std::string garbled = good;
  garbled.replace(garbled.rfind(' ') + 1, 3, "1e9x");
  EXPECT_NE(ErrorOf(garbled).find("not a finite number"), std::string::npos);
  std::string channels = good;
  channels.replace(channels.find("CHANNELS 3"), 10, "CHANNELS 999");
  EXPECT_NE(ErrorOf(channels).find("CHANNELS count"), std::string::npos);
  EXPECT_NE(ErrorOf("MOTION\n").find("HIERARCHY"), std::string::npos);
  EXPECT_NE(ErrorOf("HIERARCHY\n}\n").find("unbalanced"), std::string::npos);
  std::string deep = "HIERARCHY\nROOT a\n{\n";
  for (int i = 0; i < 5000; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\n";
  EXPECT_NE(ErrorOf(deep).find("more than 4096 joints"), std::string::npos);
  std::string frame_time = good;
  frame_time.replace(frame_time.find("Frame Time:"), 11, "Frame Time: 0 ");
  EXPECT_NE(ErrorOf(frame_time).find("Frame Time"), std::string::npos);

  // Well-formed, but not the SMPL skeleton.
  const std::string other =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.1\n0 0 0 0 0 0\n";
  EXPECT_NE(ErrorOf(other, ErrorKind::kInvalidInput).find("1 joints, SMPL has 24"),
            std::string::npos);
  std::string renamed = good;
  renamed.replace(renamed.find("L_Knee"), 6, "Lknee2");
  EXPECT_NE(ErrorOf(renamed, ErrorKind::kInvalidInput).find("'Lknee2'"), std::string::npos);
  std::string swapped = good;  // L_Knee and R_Knee exchange places: wrong parents
  swapped.replace(swapped.find("L_Knee"), 6, "R_Kxee");
  swapped.replace(swapped.find("R_Knee"), 6, "L_Knee");
  swapped.replace(swapped.find("R_Kxee"), 6, "R_Knee");
  EXPECT_NE(ErrorOf(swapped, ErrorKind::kInvalidInput).find("should be a child of"),
            std::string::npos);
}

TEST(Bvh, MissingFileIsNotFound) {
  try {
    ReadBvh(testing::ScratchDir() + "/none.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
  }
}

// Motion values print exactly as printf's "%.6f" would: exact ties go to even, tiny negatives
// keep their sign, large values keep every digit.
TEST(Bvh, ValuesPrintAsPrintfFixedSix) {
  const double values[] = {0.0,       -0.0,       0.0078125,   -0.0078125, 2.5e-7,       -2.5e-7,
                           1.0000005, 123.456789, -98.7654321, 0.1,        1e-300,       4.0e12,
                           9.5e12,    -3.0e15,    1.25e20,     0.0000015,  -179.99999951};
  const int n = static_cast<int>(std::size(values));
  motion::Motion m = testing::RandomMotion(n, 5);
  for (int f = 0; f < n; ++f) m.root_positions[f] = Eigen::Vector3d(values[f], -values[f], 1.5);
  const auto lines = Lines(SerializeBvh(m));
  ASSERT_GE(lines.size(), std::size_t(n));
  for (int f = 0; f < n; ++f) {
    const std::vector<std::string>& frame = lines[lines.size() - n + f];
    ASSERT_EQ(frame.size(), std::size_t(3 + 3 * kJointCount));
    for (int k = 0; k < 2; ++k) {
      char expected[400];
      std::snprintf(expected, sizeof expected, "%.6f", k == 0 ? values[f] : -values[f]);
      EXPECT_EQ(frame[k], expected) << f;
    }
    EXPECT_EQ(frame[2], "1.500000");
  }
}

}  // namespace
}  // namespace choreo::storage
