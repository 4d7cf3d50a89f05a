#include "core/motion/pose_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "core/motion/pose_alignment.h"
#include "core/motion/pose_distance_kernel.h"

namespace choreo::motion {
namespace {

constexpr int kXz = 2 * kJointCount;
// Below this fraction of |a|^2 + |b|^2, D^2 is dominated by float round-off: recompute exactly.
constexpr float kRefineBelow = 1e-3f;

// One side of the kernel in structure-of-arrays form (row-major float matrices).
struct Prepared {
  std::vector<float> xz;    // count x 48: x'_0..x'_23, z'_0..z'_23 (centred on the pose's centroid)
  std::vector<float> zx;    // count x 48: z'_0..z'_23, -x'_0..-x'_23 (only for `to`: gives S2)
  std::vector<float> y;     // count x 24: y - the joint's mean y over both sides
  std::vector<float> norm;  // |x'z'|^2 + |y|^2, summed in double
};

// Per-joint mean height over both sides. D_pose is unchanged by one shift of y per joint applied
// to every pose, and the smaller values lose less to cancellation in the float products.
std::array<double, kJointCount> MeanHeights(util::Span<const float> from,
                                            util::Span<const float> to) {
  std::array<double, kJointCount> mean{};
  for (const util::Span<const float>* side : {&from, &to}) {
    for (std::size_t p = 0; p < side->size; p += kPoseFloats) {
      for (int j = 0; j < kJointCount; ++j) mean[j] += (*side)[p + 3 * j + 1];
    }
  }
  const double count = double(from.size + to.size) / kPoseFloats;
  for (double& m : mean) m /= count;
  return mean;
}

Prepared Prepare(util::Span<const float> poses, const std::array<double, kJointCount>& mean_y,
                 bool with_zx) {
  const std::size_t count = poses.size / kPoseFloats;
  Prepared out;
  out.xz.resize(count * kXz);
  out.y.resize(count * kJointCount);
  out.norm.resize(count);
  if (with_zx) out.zx.resize(count * kXz);
  for (std::size_t p = 0; p < count; ++p) {
    const float* pose = poses.data + p * kPoseFloats;
    double cx = 0, cz = 0;
    for (int j = 0; j < kJointCount; ++j) cx += pose[3 * j], cz += pose[3 * j + 2];
    cx /= kJointCount, cz /= kJointCount;
    double norm = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double x = pose[3 * j] - cx, z = pose[3 * j + 2] - cz;
      const double y = pose[3 * j + 1] - mean_y[j];
      norm += x * x + z * z + y * y;
      out.xz[p * kXz + j] = static_cast<float>(x);
      out.xz[p * kXz + kJointCount + j] = static_cast<float>(z);
      out.y[p * kJointCount + j] = static_cast<float>(y);
      if (with_zx) {
        out.zx[p * kXz + j] = static_cast<float>(z);
        out.zx[p * kXz + kJointCount + j] = static_cast<float>(-x);
      }
    }
    out.norm[p] = static_cast<float>(norm);
  }
  return out;
}

std::array<double, kPoseFloats> ToDouble(const float* pose) {
  std::array<double, kPoseFloats> out;
  std::copy(pose, pose + kPoseFloats, out.begin());
  return out;
}

bool AllFinite(util::Span<const float> values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

bool Overlaps(const void* a_begin, std::size_t a_bytes, const void* b_begin, std::size_t b_bytes) {
  const std::less<const void*> before;
  const auto* a = static_cast<const char*>(a_begin);
  const auto* b = static_cast<const char*>(b_begin);
  return a_bytes && b_bytes && before(a, b + b_bytes) && before(b, a + a_bytes);
}

PoseKernel Resolve(PoseKernel kernel) {
  if (kernel != PoseKernel::kAuto) return kernel;
  if (PoseKernelAvailable(PoseKernel::kAvx512)) return PoseKernel::kAvx512;
  if (PoseKernelAvailable(PoseKernel::kAvx2)) return PoseKernel::kAvx2;
  return PoseKernel::kGeneric;
}

kernel::RowsFunction RowsFor(PoseKernel kernel) {
  switch (kernel) {
    case PoseKernel::kAvx512: return kernel::RowsAvx512;
    case PoseKernel::kAvx2: return kernel::RowsAvx2;
    default: return kernel::RowsGeneric;
  }
}

}  // namespace

bool PoseKernelAvailable(PoseKernel kernel) {
  switch (kernel) {
    case PoseKernel::kAuto:
    case PoseKernel::kGeneric: return true;
#if defined(__x86_64__) || defined(__i386__)
    case PoseKernel::kAvx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case PoseKernel::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") &&
             __builtin_cpu_supports("fma");
#endif
    default: return false;
  }
}

const char* PoseKernelName(PoseKernel kernel) {
  switch (Resolve(kernel)) {
    case PoseKernel::kAvx512: return "avx512";
    case PoseKernel::kAvx2: return "avx2";
    default: return "generic";
  }
}

bool PoseDistanceJob::Validate() const {
  if (from.size % kPoseFloats != 0 || to.size % kPoseFloats != 0) return false;
  if ((from.size && !from.data) || (to.size && !to.data)) return false;
  if (distances.size != FromCount() * ToCount() || (distances.size && !distances.data)) {
    return false;
  }
  const std::size_t out_bytes = distances.size * sizeof(float);
  if (Overlaps(distances.data, out_bytes, from.data, from.size * sizeof(float)) ||
      Overlaps(distances.data, out_bytes, to.data, to.size * sizeof(float))) {
    return false;
  }
  return AllFinite(from) && AllFinite(to);
}

void PoseDistanceJob::Run() const {
  Require(Validate(), ErrorKind::kInvalidInput,
          "PoseDistanceJob: inputs must be whole poses (24 x 3 finite floats each) and the output "
          "must hold from_count x to_count distances without overlapping them");
  Require(PoseKernelAvailable(kernel), ErrorKind::kInvalidInput,
          std::string("PoseDistanceJob: this CPU lacks the ") + PoseKernelName(kernel) +
              " instructions");
  const auto n_from = static_cast<std::ptrdiff_t>(FromCount());
  const auto n_to = static_cast<std::ptrdiff_t>(ToCount());
  if (n_from == 0 || n_to == 0) return;
  const auto mean_y = MeanHeights(from, to);
  const Prepared a = Prepare(from, mean_y, false);
  const Prepared b = Prepare(to, mean_y, true);
  const kernel::Sides sides{a.xz.data(), a.y.data(), a.norm.data(), n_from, b.xz.data(),
                            b.zx.data(), b.y.data(), b.norm.data(), n_to};
  const kernel::RowsFunction rows_function = RowsFor(Resolve(kernel));
  const std::ptrdiff_t row_blocks = (n_from + kernel::kRowBlock - 1) / kernel::kRowBlock;

  tbb::parallel_for(tbb::blocked_range<std::ptrdiff_t>(0, row_blocks), [&](const auto& blocks) {
    std::vector<float> scratch(kernel::kScratchFloats);
    for (std::ptrdiff_t block = blocks.begin(); block < blocks.end(); ++block) {
      const std::ptrdiff_t r0 = block * kernel::kRowBlock;
      const std::ptrdiff_t rows = std::min<std::ptrdiff_t>(kernel::kRowBlock, n_from - r0);
      float* out = distances.data + r0 * n_to;
      rows_function(sides, r0, rows, scratch.data(), out);
      for (std::ptrdiff_t i = 0; i < rows; ++i) {
        const float norm_a = a.norm[r0 + i];
        float* row = out + i * n_to;
        for (std::ptrdiff_t j = 0; j < n_to; ++j) {
          if (row[j] * row[j] < kRefineBelow * (norm_a + b.norm[j])) {
            const auto pa = ToDouble(from.data + (r0 + i) * kPoseFloats);
            const auto pb = ToDouble(to.data + j * kPoseFloats);
            row[j] = static_cast<float>(PoseDistance(pa.data(), pb.data()));
          }
        }
      }
    }
  });
}

std::vector<float> PosesForDistance(const JointPositions& joints, const std::vector<int>& frames,
                                    bool root_relative) {
  std::vector<float> out;
  out.reserve(frames.size() * kPoseFloats);
  for (int f : frames) {
    Require(f >= 0 && f < joints.frames, ErrorKind::kInvalidInput, [&] {
      return "PosesForDistance: frame " + std::to_string(f) + " of " +
             std::to_string(joints.frames);
    });
    const double* p = joints.Frame(f);
    for (int j = 0; j < kJointCount; ++j) {
      for (int k = 0; k < 3; ++k) {
        out.push_back(static_cast<float>(p[3 * j + k] - (root_relative ? p[k] : 0.0)));
      }
    }
  }
  return out;
}

}  // namespace choreo::motion
