#include "search/transition_costs.h"

#include "core/motion/pose_distance.h"

namespace choreo::search {

std::vector<float> RootRelative(const float* joints, std::size_t count) {
  std::vector<float> out(joints, joints + count * motion::kPoseFloats);
  for (std::size_t p = 0; p < count; ++p) {
    float* pose = out.data() + p * motion::kPoseFloats;
    const float root[3] = {pose[0], pose[1], pose[2]};
    for (int j = 0; j < motion::kJointCount; ++j) {
      for (int a = 0; a < 3; ++a) pose[j * 3 + a] -= root[a];
    }
  }
  return out;
}

std::vector<float> TransitionCosts(const CandidatePool& pool) {
  const std::size_t C = static_cast<std::size_t>(pool.size());
  const std::vector<float> first = RootRelative(pool.first_joints.data(), C);
  const std::vector<float> last = RootRelative(pool.last_joints.data(), C);
  std::vector<float> costs(C * C);
  // D_pose is symmetric, so from = first poses (rows j), to = last poses (columns k).
  motion::PoseDistanceJob job;
  job.from = first;
  job.to = last;
  job.distances = costs;
  job.Run();
  for (std::size_t j = 0; j < C; ++j) {
    if (pool.predecessor[j] >= 0) costs[j * C + std::size_t(pool.predecessor[j])] = 0.0f;
  }
  return costs;
}

std::vector<float> InitialCosts(const CandidatePool& pool, const float* joints) {
  const std::size_t C = static_cast<std::size_t>(pool.size());
  const std::vector<float> from = RootRelative(joints, 1);
  const std::vector<float> first = RootRelative(pool.first_joints.data(), C);
  std::vector<float> costs(C);
  motion::PoseDistanceJob job;
  job.from = from;
  job.to = first;
  job.distances = costs;
  job.Run();
  return costs;
}

}  // namespace choreo::search
