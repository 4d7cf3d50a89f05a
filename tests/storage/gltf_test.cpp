#include "storage/gltf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/base64.h"
#include "storage/file_util.h"
#include "storage/motion_io.h"
#include "tests/support/random_motion.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

using json = nlohmann::json;
using motion::kJointCount;

// A glTF document and its buffer, from either container.
struct Gltf {
  json document;
  std::string buffer;

  static Gltf FromText(const std::string& text) {
    Gltf out;
    out.document = json::parse(text);
    const std::string uri = out.document["buffers"][0]["uri"];
    const std::string prefix = "data:application/octet-stream;base64,";
    EXPECT_EQ(uri.substr(0, prefix.size()), prefix);
    out.buffer = Base64Decode(uri.substr(prefix.size()));
    return out;
  }
  static Gltf FromGlb(const std::string& bytes) {
    const auto word = [&](std::size_t at) {
      std::uint32_t v;
      std::memcpy(&v, bytes.data() + at, 4);
      return v;
    };
    EXPECT_EQ(bytes.substr(0, 4), "glTF");
    EXPECT_EQ(word(4), 2u);
    EXPECT_EQ(word(8), bytes.size());
    const std::uint32_t json_length = word(12);
    EXPECT_EQ(bytes.substr(16, 4), "JSON");
    EXPECT_EQ(json_length % 4, 0u);
    const std::size_t bin = 20 + json_length;
    EXPECT_EQ(bytes.substr(bin + 4, 4), std::string("BIN\0", 4));
    Gltf out;
    out.document = json::parse(bytes.substr(20, json_length));
    out.buffer = bytes.substr(bin + 8, word(bin));
    EXPECT_EQ(bin + 8 + out.buffer.size(), bytes.size());
    return out;
  }

  // The float components of accessor `index` (count x components).
  std::vector<float> Floats(int index) const {
    const json& accessor = document["accessors"][index];
    EXPECT_EQ(accessor["componentType"], 5126);
    const json& view = document["bufferViews"][accessor["bufferView"].get<int>()];
    const std::size_t offset = view["byteOffset"].get<std::size_t>();
    std::vector<float> values(view["byteLength"].get<std::size_t>() / 4);
    std::memcpy(values.data(), buffer.data() + offset, values.size() * 4);
    return values;
  }
  // The sampler output of the channel animating `path` of `node`.
  std::vector<float> Channel(int node, const std::string& path) const {
    const json& animation = document["animations"][0];
    for (const json& channel : animation["channels"]) {
      if (channel["target"]["node"] == node && channel["target"]["path"] == path) {
        return Floats(animation["samplers"][channel["sampler"].get<int>()]["output"]);
      }
    }
    ADD_FAILURE() << "no " << path << " channel for node " << node;
    return {};
  }
};

motion::Motion TestMotion(int frames = 40, double fps = 30.0) {
  motion::Motion m = testing::RandomMotion(frames, 7, 3.0);
  m.fps = fps;
  return m;
}

TEST(Gltf, JointNodesCarryTheSmplHierarchyAndRestOffsets) {
  const motion::Motion m = TestMotion();
  const Gltf gltf = Gltf::FromText(SerializeGltf(m));
  const json& nodes = gltf.document["nodes"];
  ASSERT_EQ(nodes.size(), std::size_t(kJointCount + 1));
  EXPECT_EQ(gltf.document["asset"]["version"], "2.0");
  EXPECT_EQ(gltf.document["scenes"][0]["nodes"], json::array({0, kJointCount}));
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(nodes[j]["name"], std::string(motion::SmplJointNames()[j]));
    const Eigen::Vector3d t = j == 0 ? m.root_positions[0] : motion::RestOffsets()[j];
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(nodes[j]["translation"][k].get<double>(), t[k]);
    for (int c = 1; c < kJointCount; ++c) {
      const bool listed = nodes[j].contains("children") &&
                          std::count(nodes[j]["children"].begin(), nodes[j]["children"].end(), c);
      EXPECT_EQ(listed, motion::JointParents()[c] == j) << j << " -> " << c;
    }
  }
  EXPECT_EQ(nodes[kJointCount]["skin"], 0);
  EXPECT_FALSE(nodes[kJointCount].contains("translation"));  // skinned nodes take no transform
}

TEST(Gltf, AnimationHoldsEveryFrameAsLinearKeysAtTheFrameRate) {
  const motion::Motion m = TestMotion(40, 30.0);
  const Gltf gltf = Gltf::FromText(SerializeGltf(m));
  const json& animation = gltf.document["animations"][0];
  ASSERT_EQ(animation["channels"].size(), std::size_t(kJointCount + 1));
  for (const json& sampler : animation["samplers"]) EXPECT_EQ(sampler["interpolation"], "LINEAR");
  const int input = animation["samplers"][0]["input"];
  const std::vector<float> times = gltf.Floats(input);
  ASSERT_EQ(times.size(), 40u);
  for (int f = 0; f < 40; ++f) EXPECT_FLOAT_EQ(times[f], f / 30.0f);
  EXPECT_EQ(gltf.document["accessors"][input]["max"][0].get<float>(), times.back());
  EXPECT_EQ(animation["extras"]["fps"], 30.0);
  EXPECT_EQ(animation["extras"]["frames"], 40);

  const std::vector<float> root = gltf.Channel(0, "translation");
  ASSERT_EQ(root.size(), 120u);
  for (int f = 0; f < 40; ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(root[3 * f + k], float(m.root_positions[f][k]));
  }
  for (int j = 0; j < kJointCount; ++j) {
    const std::vector<float> q = gltf.Channel(j, "rotation");
    ASSERT_EQ(q.size(), 160u);
    for (int f = 0; f < 40; ++f) {
      const Eigen::Quaterniond stored(q[4 * f + 3], q[4 * f], q[4 * f + 1], q[4 * f + 2]);
      EXPECT_LT(stored.angularDistance(m.Rotation(f, j)), 1e-6) << "frame " << f << " joint " << j;
      if (f > 0) {  // consecutive keys on one hemisphere: the interpolation takes the short way
        const float dot = q[4 * f] * q[4 * f - 4] + q[4 * f + 1] * q[4 * f - 3] +
                          q[4 * f + 2] * q[4 * f - 2] + q[4 * f + 3] * q[4 * f - 1];
        EXPECT_GE(dot, 0.0f);
      }
    }
  }
}

// Distance from `p` to the segment from the origin to `end`.
double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& end) {
  const double t = std::clamp(p.dot(end) / end.squaredNorm(), 0.0, 1.0);
  return (p - t * end).norm();
}

// The body: every vertex has weight 1 on one joint, and the inverse bind matrix of that joint
// takes it (in the joint's frame) into a box around one of the joint's bones: to a child joint,
// or past a leaf joint along half its own bone. So the skin moves each bone with its joint.
TEST(Gltf, SkinnedBodyBoxesSitOnTheBonesOfTheirJoints) {
  const Gltf gltf = Gltf::FromText(SerializeGltf(TestMotion(5)));
  const json& primitive = gltf.document["meshes"][0]["primitives"][0];
  const std::vector<float> positions = gltf.Floats(primitive["attributes"]["POSITION"]);
  const std::vector<float> weights = gltf.Floats(primitive["attributes"]["WEIGHTS_0"]);
  const std::vector<float> inverse_bind =
      gltf.Floats(gltf.document["skins"][0]["inverseBindMatrices"]);
  EXPECT_EQ(gltf.document["skins"][0]["joints"].size(), std::size_t(kJointCount));
  const json& joints_accessor =
      gltf.document["accessors"][primitive["attributes"]["JOINTS_0"].get<int>()];
  EXPECT_EQ(joints_accessor["componentType"], 5121);
  const json& view = gltf.document["bufferViews"][joints_accessor["bufferView"].get<int>()];
  const auto* joints =
      reinterpret_cast<const std::uint8_t*>(gltf.buffer.data() + view["byteOffset"].get<int>());
  const json& position_accessor =
      gltf.document["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  const std::size_t vertices = positions.size() / 3;
  EXPECT_EQ(vertices, std::size_t(23 + 5) * 24);  // a box per bone and one past each leaf
  std::vector<int> used(kJointCount, 0);
  for (std::size_t v = 0; v < vertices; ++v) {
    EXPECT_EQ(weights[4 * v], 1.0f);
    const int joint = joints[4 * v];
    ASSERT_LT(joint, kJointCount);
    ++used[joint];
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(positions[3 * v + k], position_accessor["min"][k].get<float>());
      EXPECT_LE(positions[3 * v + k], position_accessor["max"][k].get<float>());
    }
    const Eigen::Map<const Eigen::Matrix4f> ibm(&inverse_bind[16 * joint]);
    const Eigen::Vector3d local =
        (ibm * Eigen::Vector4f(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1))
            .head<3>()
            .cast<double>();
    std::vector<Eigen::Vector3d> bones;
    for (int c = 0; c < kJointCount; ++c) {
      if (motion::JointParents()[c] == joint) bones.push_back(motion::RestOffsets()[c]);
    }
    if (bones.empty()) bones.push_back(0.5 * motion::RestOffsets()[joint]);
    double nearest = 1e9;
    for (const Eigen::Vector3d& bone : bones) {
      nearest = std::min(nearest, DistanceToSegment(local, bone));
    }
    EXPECT_LT(nearest, 0.05 * std::sqrt(2.0) + 1e-6) << "vertex " << v << " of joint " << joint;
  }
  for (int j = 0; j < kJointCount; ++j) EXPECT_GT(used[j], 0) << "joint " << j << " moves nothing";
}

TEST(Gltf, GlbHoldsTheSameDocumentAndBuffer) {
  const motion::Motion m = TestMotion();
  const Gltf text = Gltf::FromText(SerializeGltf(m));
  const Gltf binary = Gltf::FromGlb(SerializeGlb(m));
  json expected = text.document;
  expected["buffers"][0].erase("uri");
  EXPECT_EQ(binary.document, expected);
  EXPECT_EQ(binary.buffer, text.buffer);
  EXPECT_EQ(binary.buffer.size(), binary.document["buffers"][0]["byteLength"].get<std::size_t>());
}

TEST(Gltf, ProvenanceAndAttributesGoIntoExtras) {
  GltfWriteOptions options;
  options.attributes = {{"source", "in.bvh"}, {"generator", "choreo generate"}};
  options.provenance_json = R"({"format": "choreo-provenance", "segments": [{"track": 3}]})";
  const Gltf gltf = Gltf::FromGlb(SerializeGlb(TestMotion(), options));
  EXPECT_EQ(gltf.document["asset"]["extras"]["source"], "in.bvh");
  EXPECT_EQ(gltf.document["asset"]["extras"]["generator"], "choreo generate");
  const json& provenance = gltf.document["animations"][0]["extras"]["provenance"];
  EXPECT_EQ(provenance["format"], "choreo-provenance");
  EXPECT_EQ(provenance["segments"][0]["track"], 3);
  options.provenance_json = "{not json";
  EXPECT_THROW(SerializeGlb(TestMotion(), options), std::exception);
}

TEST(Gltf, EqualMotionsGiveEqualBytes) {
  EXPECT_EQ(SerializeGlb(TestMotion()), SerializeGlb(TestMotion()));
  EXPECT_EQ(SerializeGltf(TestMotion()), SerializeGltf(TestMotion()));
  EXPECT_NE(SerializeGlb(TestMotion()), SerializeGlb(TestMotion(41)));
}

TEST(Gltf, MotionIoWritesGltfAndGlbByExtensionButDoesNotReadThem) {
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = TestMotion();
  WriteMotion(dir + "/a.gltf", m);
  WriteMotion(dir + "/a.GLB", m);
  EXPECT_EQ(ReadFile(dir + "/a.gltf"), SerializeGltf(m));
  EXPECT_EQ(ReadFile(dir + "/a.GLB"), SerializeGlb(m));
  EXPECT_TRUE(IsMotionOutputFile("x.glb"));
  EXPECT_TRUE(IsMotionOutputFile("x.gltf"));
  EXPECT_TRUE(IsMotionOutputFile("x.bvh"));
  EXPECT_FALSE(IsMotionOutputFile("x.fbx"));
  EXPECT_FALSE(IsMotionFile("x.glb"));
  try {
    ReadMotion(dir + "/a.gltf");
    ADD_FAILURE() << "read a glTF";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kFormat);
    EXPECT_NE(std::string(e.what()).find("does not read"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteMotion(dir + "/a.fbx", m), Error);
}

// ---- the real tools (ctest label `tools`) ----

std::string ValidatorScript() {
  return testing::SourceDir() + "/scripts/gltf_validate.js";
}

TEST(GltfTools, KhronosValidatorReportsNoErrorsAndNoWarnings) {
  CHOREO_REQUIRE_TOOL(testing::ProgramAvailable("node"), "node (Debian nodejs) is not installed");
  const std::string dir = testing::ScratchDir();
  GltfWriteOptions options;
  options.attributes = {{"source", "test"}};
  options.provenance_json = R"({"format": "choreo-provenance"})";
  const motion::Motion m = TestMotion(200, 60.0);
  WriteGltf(dir + "/dance.gltf", m, options);
  WriteGltf(dir + "/dance.glb", m, options);
  WriteGltf(dir + "/one.glb", TestMotion(1));
  const testing::RunResult run =
      testing::RunShell("node '" + ValidatorScript() + "' '" + dir + "/dance.gltf' '" + dir +
                        "/dance.glb' '" + dir + "/one.glb'");
  CHOREO_REQUIRE_TOOL(run.exit_code != 3, run.err);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* name : {"dance.gltf", "dance.glb", "one.glb"}) {
    EXPECT_NE(run.out.find(std::string(name) + ": validator"), std::string::npos) << run.out;
  }
  std::size_t clean = 0;
  for (std::size_t at = 0; (at = run.out.find("0 errors, 0 warnings", at)) != std::string::npos;
       ++at) {
    ++clean;
  }
  EXPECT_EQ(clean, 3u) << run.out;
}

TEST(GltfTools, ValidatorScriptFailsOnABrokenFile) {
  CHOREO_REQUIRE_TOOL(testing::ProgramAvailable("node"), "node (Debian nodejs) is not installed");
  const std::string dir = testing::ScratchDir();
  json document = json::parse(SerializeGltf(TestMotion()));
  document["accessors"][0]["count"] = 5;  // disagrees with its buffer view and the mesh
  WriteFileAtomically(dir + "/broken.gltf", document.dump());
  const testing::RunResult run =
      testing::RunShell("node '" + ValidatorScript() + "' '" + dir + "/broken.gltf'");
  CHOREO_REQUIRE_TOOL(run.exit_code != 3, run.err);
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
}

std::string Blender(const std::string& script, const std::vector<std::string>& args) {
  std::string command =
      "blender -b --factory-startup -P '" + testing::SourceDir() + "/scripts/" + script + "' --";
  for (const std::string& a : args) command += " '" + a + "'";
  const testing::RunResult run = testing::RunShell(command);
  EXPECT_EQ(run.exit_code, 0) << command << "\n" << run.out << run.err;
  return run.out;
}

// Blender imports choreo's BVH, glTF and GLB, and the FBX that scripts/to_fbx.py makes of the BVH
// and of the GLB: every joint of every sampled frame within 1 mm of choreo's FK, and the same
// frame count and rate.
TEST(GltfTools, BlenderImportsBvhGltfAndFbxWithTheJointsOfChoreosFk) {
  CHOREO_REQUIRE_TOOL(testing::ProgramAvailable("blender"), "blender is not installed");
  const std::string dir = testing::ScratchDir();
  const motion::Motion m = TestMotion(90, 30.0);
  WriteMotion(dir + "/dance.bvh", m);
  WriteMotion(dir + "/dance.gltf", m);
  WriteMotion(dir + "/dance.glb", m);
  Blender("to_fbx.py",
          {dir + "/dance.glb", dir + "/from_glb.fbx", dir + "/dance.bvh", dir + "/from_bvh.fbx"});
  const std::vector<std::string> files = {dir + "/dance.bvh", dir + "/dance.gltf",
                                          dir + "/dance.glb", dir + "/from_glb.fbx",
                                          dir + "/from_bvh.fbx"};
  std::vector<std::string> args = {dir + "/joints.json"};
  args.insert(args.end(), files.begin(), files.end());
  Blender("blender_joints.py", args);
  const json report = json::parse(ReadFile(dir + "/joints.json"));
  const motion::JointPositions fk = motion::ForwardKinematics(m);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(report.contains(file));
    const json& r = report[file];
    EXPECT_EQ(r["frames"], m.FrameCount());
    EXPECT_NEAR(r["fps"].get<double>(), m.fps, 1e-6 * m.fps);  // float32 key times
    ASSERT_GE(r["samples"].size(), 4u);
    double worst = 0;
    for (const json& sample : r["samples"]) {
      const int frame = sample["frame"];
      ASSERT_EQ(sample["joints"].size(), std::size_t(kJointCount));
      for (int j = 0; j < kJointCount; ++j) {
        const std::string name(motion::SmplJointNames()[j]);
        ASSERT_TRUE(sample["joints"].contains(name)) << name;
        const json& p = sample["joints"][name];
        const Eigen::Vector3d blender(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
        worst = std::max(worst, (blender - fk.At(frame, j)).norm());
      }
    }
    EXPECT_LE(worst, 1e-3) << "worst joint " << worst * 1e3 << " mm";
    std::printf("%s: %d frames at %g fps, worst joint %.4f mm from choreo's FK\n",
                std::filesystem::path(file).filename().string().c_str(), r["frames"].get<int>(),
                r["fps"].get<double>(), worst * 1e3);
  }
}

}  // namespace
}  // namespace choreo::storage
