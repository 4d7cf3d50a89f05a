#include "core/motion/pose_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "core/motion/pose_alignment.h"

namespace choreo::motion {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowArray = Eigen::Array<float, 1, Eigen::Dynamic>;

constexpr int kXz = 2 * kJointCount;
// Rows of `from` per task and columns of `to` per product: the three float blocks of products
// (3 x 64 x 512 x 4 bytes) stay in the L2 cache.
constexpr int kRowBlock = 64;
constexpr int kColumnBlock = 512;
// Below this fraction of |a|^2 + |b|^2, D^2 is dominated by float round-off: recompute exactly.
constexpr float kRefineBelow = 1e-3f;

// One side of the kernel in structure-of-arrays form.
struct Prepared {
  RowMatrix xz;   // count x 48: x'_0..x'_23, z'_0..z'_23 (centred on the pose's centroid)
  RowMatrix zx;   // count x 48: z'_0..z'_23, -x'_0..-x'_23 (only for `to`: gives S2)
  RowMatrix y;    // count x 24: y - the joint's mean y over both sides
  RowArray norm;  // |x'z'|^2 + |y|^2, summed in double
};

// Per-joint mean height over both sides. D_pose is unchanged by one shift of y per joint applied
// to every pose, and the smaller values lose less to cancellation in the float products.
std::array<double, kJointCount> MeanHeights(Span<const float> from, Span<const float> to) {
  std::array<double, kJointCount> mean{};
  for (const Span<const float>* side : {&from, &to}) {
    for (std::size_t p = 0; p < side->size; p += kPoseFloats) {
      for (int j = 0; j < kJointCount; ++j) mean[j] += (*side)[p + 3 * j + 1];
    }
  }
  const double count = double(from.size + to.size) / kPoseFloats;
  for (double& m : mean) m /= count;
  return mean;
}

Prepared Prepare(Span<const float> poses, const std::array<double, kJointCount>& mean_y,
                 bool with_zx) {
  const Eigen::Index count = static_cast<Eigen::Index>(poses.size / kPoseFloats);
  Prepared out;
  out.xz.resize(count, kXz);
  out.y.resize(count, kJointCount);
  out.norm.resize(count);
  if (with_zx) out.zx.resize(count, kXz);
  for (Eigen::Index p = 0; p < count; ++p) {
    const float* pose = poses.data + p * kPoseFloats;
    double cx = 0, cz = 0;
    for (int j = 0; j < kJointCount; ++j) cx += pose[3 * j], cz += pose[3 * j + 2];
    cx /= kJointCount, cz /= kJointCount;
    double norm = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double x = pose[3 * j] - cx, z = pose[3 * j + 2] - cz;
      const double y = pose[3 * j + 1] - mean_y[j];
      norm += x * x + z * z + y * y;
      out.xz(p, j) = static_cast<float>(x);
      out.xz(p, kJointCount + j) = static_cast<float>(z);
      out.y(p, j) = static_cast<float>(y);
      if (with_zx) {
        out.zx(p, j) = static_cast<float>(z);
        out.zx(p, kJointCount + j) = static_cast<float>(-x);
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

bool AllFinite(Span<const float> values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

bool Overlaps(const void* a_begin, std::size_t a_bytes, const void* b_begin, std::size_t b_bytes) {
  const std::less<const void*> before;
  const auto* a = static_cast<const char*>(a_begin);
  const auto* b = static_cast<const char*>(b_begin);
  return a_bytes && b_bytes && before(a, b + b_bytes) && before(b, a + a_bytes);
}

}  // namespace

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
  const auto n_from = static_cast<Eigen::Index>(FromCount());
  const auto n_to = static_cast<Eigen::Index>(ToCount());
  if (n_from == 0 || n_to == 0) return;
  const auto mean_y = MeanHeights(from, to);
  const Prepared a = Prepare(from, mean_y, false);
  const Prepared b = Prepare(to, mean_y, true);
  const Eigen::Index row_blocks = (n_from + kRowBlock - 1) / kRowBlock;

  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, row_blocks), [&](const auto& blocks) {
    RowMatrix s1(kRowBlock, kColumnBlock), s2(kRowBlock, kColumnBlock), s3(kRowBlock, kColumnBlock);
    for (Eigen::Index block = blocks.begin(); block < blocks.end(); ++block) {
      const Eigen::Index r0 = block * kRowBlock;
      const Eigen::Index rows = std::min<Eigen::Index>(kRowBlock, n_from - r0);
      for (Eigen::Index c0 = 0; c0 < n_to; c0 += kColumnBlock) {
        const Eigen::Index cols = std::min<Eigen::Index>(kColumnBlock, n_to - c0);
        const auto a_xz = a.xz.middleRows(r0, rows);
        const auto a_y = a.y.middleRows(r0, rows);
        s1.topLeftCorner(rows, cols).noalias() = a_xz * b.xz.middleRows(c0, cols).transpose();
        s2.topLeftCorner(rows, cols).noalias() = a_xz * b.zx.middleRows(c0, cols).transpose();
        s3.topLeftCorner(rows, cols).noalias() = a_y * b.y.middleRows(c0, cols).transpose();
        const auto norm_b = b.norm.segment(c0, cols);
        for (Eigen::Index i = 0; i < rows; ++i) {
          const float norm_a = a.norm[r0 + i];
          float* out = distances.data + (r0 + i) * n_to + c0;
          Eigen::Map<RowArray> d(out, cols);
          const auto p1 = s1.row(i).head(cols).array();
          const auto p2 = s2.row(i).head(cols).array();
          const auto p3 = s3.row(i).head(cols).array();
          d = ((norm_b + norm_a) - 2.0f * ((p1.square() + p2.square()).sqrt() + p3))
                  .max(0.0f)
                  .sqrt();
          for (Eigen::Index j = 0; j < cols; ++j) {
            if (out[j] * out[j] < kRefineBelow * (norm_a + norm_b[j])) {
              const auto pa = ToDouble(from.data + (r0 + i) * kPoseFloats);
              const auto pb = ToDouble(to.data + (c0 + j) * kPoseFloats);
              out[j] = static_cast<float>(PoseDistance(pa.data(), pb.data()));
            }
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
    Require(
        f >= 0 && f < joints.frames, ErrorKind::kInvalidInput,
        "PosesForDistance: frame " + std::to_string(f) + " of " + std::to_string(joints.frames));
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
