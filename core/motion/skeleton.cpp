#include "core/motion/skeleton.h"

#include <cctype>
#include <string>

namespace choreo::motion {

const std::array<std::string_view, kJointCount>& JointNames() {
  static const std::array<std::string_view, kJointCount> names = {
      "root",   "lhip",        "rhip",        "belly",  "lknee",     "rknee",
      "spine",  "lankle",      "rankle",      "chest",  "ltoes",     "rtoes",
      "neck",   "linshoulder", "rinshoulder", "head",   "lshoulder", "rshoulder",
      "lelbow", "relbow",      "lwrist",      "rwrist", "lhand",     "rhand"};
  return names;
}

const std::array<std::string_view, kJointCount>& SmplJointNames() {
  static const std::array<std::string_view, kJointCount> names = {
      "Pelvis",  "L_Hip",    "R_Hip",    "Spine1",  "L_Knee",     "R_Knee",
      "Spine2",  "L_Ankle",  "R_Ankle",  "Spine3",  "L_Foot",     "R_Foot",
      "Neck",    "L_Collar", "R_Collar", "Head",    "L_Shoulder", "R_Shoulder",
      "L_Elbow", "R_Elbow",  "L_Wrist",  "R_Wrist", "L_Hand",     "R_Hand"};
  return names;
}

const std::array<int, kJointCount>& JointParents() {
  static const std::array<int, kJointCount> parents = {
      -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  return parents;
}

const std::array<Eigen::Vector3d, kJointCount>& RestOffsets() {
  static const std::array<Eigen::Vector3d, kJointCount> offsets = {
      Eigen::Vector3d(0.00000000, 0.00000000, 0.00000000),
      Eigen::Vector3d(0.05858135, -0.08228004, -0.01766408),
      Eigen::Vector3d(-0.06030973, -0.09051332, -0.01354254),
      Eigen::Vector3d(0.00443945, 0.12440352, -0.03838522),
      Eigen::Vector3d(0.04345142, -0.38646945, 0.00803700),
      Eigen::Vector3d(-0.04325663, -0.38368791, -0.00484304),
      Eigen::Vector3d(0.00448844, 0.13795640, 0.02682033),
      Eigen::Vector3d(-0.01479032, -0.42687458, -0.03742800),
      Eigen::Vector3d(0.01905555, -0.42004550, -0.03456167),
      Eigen::Vector3d(-0.00226458, 0.05603239, 0.00285505),
      Eigen::Vector3d(0.04105436, -0.06028581, 0.12204243),
      Eigen::Vector3d(-0.03483987, -0.06210566, 0.13032329),
      Eigen::Vector3d(-0.01339020, 0.21163553, -0.03346758),
      Eigen::Vector3d(0.07170245, 0.11399969, -0.01889817),
      Eigen::Vector3d(-0.08295366, 0.11247234, -0.02370739),
      Eigen::Vector3d(0.01011321, 0.08893734, 0.05040987),
      Eigen::Vector3d(0.12292141, 0.04520509, -0.01904600),
      Eigen::Vector3d(-0.11322832, 0.04685326, -0.00847207),
      Eigen::Vector3d(0.25533190, -0.01564902, -0.02294649),
      Eigen::Vector3d(-0.26012748, -0.01436928, -0.03126873),
      Eigen::Vector3d(0.26570925, 0.01269811, -0.00737473),
      Eigen::Vector3d(-0.26910836, 0.00679372, -0.00602676),
      Eigen::Vector3d(0.08669055, -0.01063603, -0.01559429),
      Eigen::Vector3d(-0.08875370, -0.00865157, -0.01010708),
  };
  return offsets;
}

double BoneLength(int joint) {
  return RestOffsets()[joint].norm();
}

int FindJoint(std::string_view name) {
  const auto& names = JointNames();
  for (int j = 0; j < kJointCount; ++j) {
    if (names[j] == name) return j;
  }
  return -1;
}

int FindJointAnyName(std::string_view name) {
  const auto lower = [](std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string wanted = lower(name);
  for (int j = 0; j < kJointCount; ++j) {
    if (lower(JointNames()[j]) == wanted || lower(SmplJointNames()[j]) == wanted) return j;
  }
  return -1;
}

}  // namespace choreo::motion
