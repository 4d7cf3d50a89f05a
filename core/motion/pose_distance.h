// The batched pose-distance kernel: D_pose (pose_alignment.h) from every `from` pose to every
// `to` pose, by the closed form of docs/architecture.md. Per pose, x and z are centred on the
// pose's own centroid and the sums of squares are taken once; per pair only three inner products
// over the joints remain,
//   S1 = sum x'_a x'_b + z'_a z'_b,  S2 = sum x'_a z'_b - z'_a x'_b,  S3 = sum y_a y_b,
//   D^2 = |a'_xz|^2 + |b'_xz|^2 - 2 sqrt(S1^2 + S2^2) + |y_a|^2 + |y_b|^2 - 2 S3,
// which for all pairs are small float matrix products (from_count x 48 times 48 x to_count).
// Pairs whose D^2 is small against the sums of squares (so float cancellation would dominate:
// near-identical poses, e.g. consecutive source segments that share a frame) are recomputed
// exactly in double with AlignPoses, so D_pose of identical poses is 0.
//
// Threaded with TBB over fixed blocks of rows; every output element is computed by the same code
// path whatever the thread count, so results are byte-identical at any -j.
#pragma once

#include <vector>

#include "core/motion/motion.h"
#include "core/util/span.h"

namespace choreo::motion {

inline constexpr int kPoseFloats = kJointCount * 3;  // one pose: 24 joints x xyz

// The instruction set of the float products. kAuto takes the widest the CPU has. Results differ
// between instruction sets at float round-off (~1e-6 m), never between runs or thread counts.
enum class PoseKernel { kAuto, kGeneric, kAvx2, kAvx512 };
bool PoseKernelAvailable(PoseKernel kernel);
// "generic", "avx2", "avx512"; for kAuto, the name of the kernel it picks.
const char* PoseKernelName(PoseKernel kernel);

struct PoseDistanceJob {
  util::Span<const float> from;  // from_count x 24 x 3 joint positions (metres, y up)
  util::Span<const float> to;    // to_count x 24 x 3
  // from_count x to_count, row-major: [i * to_count + j] = D(from_i, to_j)
  util::Span<float> distances;
  PoseKernel kernel = PoseKernel::kAuto;

  std::size_t FromCount() const { return from.size / kPoseFloats; }
  std::size_t ToCount() const { return to.size / kPoseFloats; }
  // Spans hold whole poses, the output has room for every pair, nothing aliases, values finite.
  bool Validate() const;
  // Fills `distances`. Throws Error(kInvalidInput) if Validate() fails or `kernel` is not
  // available on this CPU.
  void Run() const;
};

// Poses for the kernel from FK joint positions: the given frames, as floats, and (by default)
// relative to the root joint, as D_pose measures them.
std::vector<float> PosesForDistance(const JointPositions& joints, const std::vector<int>& frames,
                                    bool root_relative = true);

}  // namespace choreo::motion
