#include "storage/gltf.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "storage/base64.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

using json = nlohmann::json;
using motion::kJointCount;

// glTF enumerations (glTF 2.0 specification, 3.6 and 5.x).
constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kBodyNode = kJointCount;

// The binary buffer and the bufferViews / accessors that describe it.
class BufferBuilder {
 public:
  // Appends `size` bytes as a new bufferView (4-byte aligned, as every accessor here needs).
  int View(const void* data, std::size_t size, int target = 0) {
    bytes_.resize((bytes_.size() + 3) & ~std::size_t{3}, '\0');
    json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target != 0) view["target"] = target;
    bytes_.append(static_cast<const char*>(data), size);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size()) - 1;
  }
  template <typename T>
  int Accessor(const std::vector<T>& values, int component_type, const char* type, int count,
               int target = 0, json extra = json::object()) {
    extra["bufferView"] = View(values.data(), values.size() * sizeof(T), target);
    extra["componentType"] = component_type;
    extra["count"] = count;
    extra["type"] = type;
    accessors_.push_back(std::move(extra));
    return static_cast<int>(accessors_.size()) - 1;
  }
  std::string& bytes() { return bytes_; }
  json& views() { return views_; }
  json& accessors() { return accessors_; }

 private:
  std::string bytes_;
  json views_ = json::array();
  json accessors_ = json::array();
};

// Rest position of every joint with the root at the origin (identity rotations): the bind pose.
std::array<Eigen::Vector3d, kJointCount> RestPositions() {
  std::array<Eigen::Vector3d, kJointCount> p;
  for (int j = 0; j < kJointCount; ++j) {
    const int parent = motion::JointParents()[j];
    p[j] = parent < 0 ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                      : Eigen::Vector3d(p[parent] + motion::RestOffsets()[j]);
  }
  return p;
}

struct BodyMesh {
  std::vector<float> positions, normals, weights;
  std::vector<std::uint8_t> joints;
  std::vector<std::uint16_t> indices;
  std::array<float, 3> min{1e30f, 1e30f, 1e30f}, max{-1e30f, -1e30f, -1e30f};

  // A box from `a` to `b` (bind-pose metres), `half_width` either side of the axis, moved by
  // `joint`: 6 faces of 4 vertices each so every face has its own flat normal.
  void AddBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double half_width, int joint) {
    const Eigen::Vector3d axis = b - a;
    const Eigen::Vector3d d = axis.normalized();
    const Eigen::Vector3d helper =
        std::abs(d.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d u = d.cross(helper).normalized() * half_width;
    const Eigen::Vector3d v = d.cross(u).normalized() * half_width;
    // A corner from coordinates in [-1, 1]: s along the bone (-1 = a, +1 = b), t along u, r along
    // v.
    const auto corner = [&](double s, double t, double r) {
      return Eigen::Vector3d(a + 0.5 * (s + 1) * axis + t * u + r * v);
    };
    const std::array<Eigen::Vector3d, 3> frame = {d, u.normalized(), v.normalized()};
    for (int k = 0; k < 3; ++k) {
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d normal = sign * frame[k];
        std::array<Eigen::Vector3d, 4> quad;
        const double square[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int c = 0; c < 4; ++c) {
          double coordinates[3];
          coordinates[k] = sign;
          coordinates[(k + 1) % 3] = square[c][0];
          coordinates[(k + 2) % 3] = square[c][1];
          quad[c] = corner(coordinates[0], coordinates[1], coordinates[2]);
        }
        // Counter-clockwise seen from outside, as glTF's front faces are.
        if ((quad[1] - quad[0]).cross(quad[2] - quad[0]).dot(normal) < 0)
          std::swap(quad[1], quad[3]);
        const auto first = static_cast<std::uint16_t>(positions.size() / 3);
        for (const Eigen::Vector3d& q : quad) AddVertex(q, normal, joint);
        for (int i : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(first + i));
      }
    }
  }

  void AddVertex(const Eigen::Vector3d& position, const Eigen::Vector3d& normal, int joint) {
    for (int i = 0; i < 3; ++i) {
      const float value = static_cast<float>(position[i]);
      positions.push_back(value);
      normals.push_back(static_cast<float>(normal[i]));
      min[i] = std::min(min[i], value);
      max[i] = std::max(max[i], value);
    }
    joints.insert(joints.end(), {static_cast<std::uint8_t>(joint), 0, 0, 0});
    weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  }
};

// One box per bone, moved by the parent joint (the bone turns with it), and a box half a bone
// long past each leaf joint (head, hands, feet), moved by the leaf.
BodyMesh MakeBody() {
  const auto rest = RestPositions();
  BodyMesh body;
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = motion::JointParents()[j];
    const double length = motion::BoneLength(j);
    body.AddBox(rest[parent], rest[j], std::clamp(0.18 * length, 0.02, 0.05), parent);
    const bool leaf = std::find(motion::JointParents().begin(), motion::JointParents().end(), j) ==
                      motion::JointParents().end();
    if (leaf) {
      body.AddBox(rest[j], rest[j] + 0.5 * motion::RestOffsets()[j],
                  std::clamp(0.3 * length, 0.02, 0.05), j);
    }
  }
  return body;
}

json Vector(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

json JointNodes(const motion::Motion& m) {
  json nodes = json::array();
  for (int j = 0; j < kJointCount; ++j) {
    json node = {{"name", std::string(motion::SmplJointNames()[j])},
                 {"translation", Vector(j == 0 ? m.root_positions[0] : motion::RestOffsets()[j])}};
    json children = json::array();
    for (int c = j + 1; c < kJointCount; ++c) {
      if (motion::JointParents()[c] == j) children.push_back(c);
    }
    if (!children.empty()) node["children"] = children;
    nodes.push_back(std::move(node));
  }
  nodes.push_back({{"name", "Body"}, {"mesh", 0}, {"skin", 0}});
  return nodes;
}

json BodyAndSkin(BufferBuilder* buffer, json* document) {
  const BodyMesh body = MakeBody();
  const int vertices = static_cast<int>(body.positions.size() / 3);
  json attributes;
  attributes["POSITION"] = buffer->Accessor(body.positions, kFloat, "VEC3", vertices, kArrayBuffer,
                                            {{"min", body.min}, {"max", body.max}});
  attributes["NORMAL"] = buffer->Accessor(body.normals, kFloat, "VEC3", vertices, kArrayBuffer);
  attributes["JOINTS_0"] =
      buffer->Accessor(body.joints, kUnsignedByte, "VEC4", vertices, kArrayBuffer);
  attributes["WEIGHTS_0"] = buffer->Accessor(body.weights, kFloat, "VEC4", vertices, kArrayBuffer);
  const int indices = buffer->Accessor(body.indices, kUnsignedShort, "SCALAR",
                                       static_cast<int>(body.indices.size()), kElementArrayBuffer);
  (*document)["meshes"] = json::array(
      {{{"name", "Body"},
        {"primitives",
         json::array({{{"attributes", attributes}, {"indices", indices}, {"material", 0}}})}}});
  (*document)["materials"] =
      json::array({{{"name", "Body"},
                    {"pbrMetallicRoughness",
                     {{"baseColorFactor", {0.8, 0.55, 0.3, 1.0}}, {"metallicFactor", 0.0}}}}});
  // Inverse bind matrices (column major): the bind pose has identity rotations, so each is a
  // translation by minus the joint's rest position.
  const auto rest = RestPositions();
  std::vector<float> inverse_bind;
  for (int j = 0; j < kJointCount; ++j) {
    const float m[16] = {1,
                         0,
                         0,
                         0,
                         0,
                         1,
                         0,
                         0,
                         0,
                         0,
                         1,
                         0,
                         float(-rest[j].x()),
                         float(-rest[j].y()),
                         float(-rest[j].z()),
                         1};
    inverse_bind.insert(inverse_bind.end(), m, m + 16);
  }
  json joints = json::array();
  for (int j = 0; j < kJointCount; ++j) joints.push_back(j);
  return json::array(
      {{{"name", "SMPL"},
        {"inverseBindMatrices", buffer->Accessor(inverse_bind, kFloat, "MAT4", kJointCount)},
        {"skeleton", 0},
        {"joints", joints}}});
}

json Animation(const motion::Motion& m, const GltfWriteOptions& options, BufferBuilder* buffer) {
  const int frames = m.FrameCount();
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(f / m.fps);
  const int input = buffer->Accessor(
      times, kFloat, "SCALAR", frames, 0,
      {{"min", json::array({times.front()})}, {"max", json::array({times.back()})}});
  json samplers = json::array(), channels = json::array();
  const auto add = [&](int output, int node, const char* path) {
    channels.push_back(
        {{"sampler", samplers.size()}, {"target", {{"node", node}, {"path", path}}}});
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
  };
  std::vector<float> values(std::size_t(frames) * 3);
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < 3; ++i) values[3 * f + i] = static_cast<float>(m.root_positions[f][i]);
  }
  add(buffer->Accessor(values, kFloat, "VEC3", frames), 0, "translation");
  values.resize(std::size_t(frames) * 4);
  for (int j = 0; j < kJointCount; ++j) {
    Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
    for (int f = 0; f < frames; ++f) {
      // The short way between keys, whatever the interpolator does with the sign.
      previous = motion::SameHemisphere(m.Rotation(f, j).normalized(), previous);
      const double xyzw[4] = {previous.x(), previous.y(), previous.z(), previous.w()};
      for (int i = 0; i < 4; ++i) values[4 * f + i] = static_cast<float>(xyzw[i]);
    }
    add(buffer->Accessor(values, kFloat, "VEC4", frames), j, "rotation");
  }
  json extras = {{"fps", m.fps}, {"frames", frames}};
  if (!options.provenance_json.empty()) {
    extras["provenance"] = json::parse(options.provenance_json);
  }
  return json::array(
      {{{"name", "dance"}, {"channels", channels}, {"samplers", samplers}, {"extras", extras}}});
}

// The document without its buffer's location, and the buffer's bytes.
json Document(const motion::Motion& m, const GltfWriteOptions& options, std::string* bytes) {
  Require(m.FrameCount() > 0, ErrorKind::kInvalidInput, "glTF export: the motion has no frames");
  BufferBuilder buffer;
  json document;
  document["asset"] = {{"version", "2.0"}, {"generator", "choreo"}};
  if (!options.attributes.empty()) document["asset"]["extras"] = options.attributes;
  document["scene"] = 0;
  document["scenes"] = json::array({{{"name", "choreo"}, {"nodes", {0, kBodyNode}}}});
  document["nodes"] = JointNodes(m);
  document["skins"] = BodyAndSkin(&buffer, &document);
  document["animations"] = Animation(m, options, &buffer);
  buffer.bytes().resize((buffer.bytes().size() + 3) & ~std::size_t{3}, '\0');
  document["bufferViews"] = std::move(buffer.views());
  document["accessors"] = std::move(buffer.accessors());
  document["buffers"] = json::array({{{"byteLength", buffer.bytes().size()}}});
  *bytes = std::move(buffer.bytes());
  return document;
}

void AppendUint32(std::string* out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

}  // namespace

std::string SerializeGltf(const motion::Motion& motion, const GltfWriteOptions& options) {
  std::string bytes;
  json document = Document(motion, options, &bytes);
  // The base64 text goes in after dumping: the JSON dump would scan its megabytes for escapes.
  const std::string prefix = "data:application/octet-stream;base64,";
  document["buffers"][0]["uri"] = prefix;
  const std::string text = document.dump();
  // The last "buffers" key is the document's own: the user's extras come earlier (asset,
  // animations), and the keys after it (materials ... skins) hold none.
  const std::size_t buffers = text.rfind("\"buffers\":[{");
  const std::size_t uri = text.find("\"uri\":\"" + prefix + "\"", buffers);
  Require(buffers != std::string::npos && uri != std::string::npos, ErrorKind::kInternal,
          "glTF export: the buffer's uri is not where it was put");
  const std::size_t split = uri + 7 + prefix.size();
  std::string out;
  out.reserve(text.size() + (bytes.size() + 2) / 3 * 4 + 1);
  out.append(text, 0, split);
  AppendBase64(bytes, &out);
  out.append(text, split);
  out += '\n';
  return out;
}

std::string SerializeGlb(const motion::Motion& motion, const GltfWriteOptions& options) {
  std::string bytes;
  std::string text = Document(motion, options, &bytes).dump();
  text.resize((text.size() + 3) & ~std::size_t{3}, ' ');  // the JSON chunk pads with spaces
  const std::size_t total = 12 + 8 + text.size() + 8 + bytes.size();
  Require(total < (std::uint64_t{1} << 32), ErrorKind::kInvalidInput,
          "glTF export: the motion is too long for one .glb (4 GB)");
  std::string out;
  out.reserve(total);
  out += "glTF";
  AppendUint32(&out, 2);
  AppendUint32(&out, static_cast<std::uint32_t>(total));
  AppendUint32(&out, static_cast<std::uint32_t>(text.size()));
  out += "JSON";
  out += text;
  AppendUint32(&out, static_cast<std::uint32_t>(bytes.size()));
  out.append("BIN\0", 4);
  out += bytes;
  return out;
}

void WriteGltf(const std::string& path, const motion::Motion& motion,
               const GltfWriteOptions& options) {
  WriteFileAtomically(path, LowerExtension(path) == "glb" ? SerializeGlb(motion, options)
                                                          : SerializeGltf(motion, options));
}

}  // namespace choreo::storage
