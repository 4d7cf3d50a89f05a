#include "core/motion/transition.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "core/motion/spline.h"

namespace choreo::motion {
namespace {

// Weights w with sum_i w_i y(x_i) = p'(0) for the least-squares polynomial p of degree
// min(2, n - 1) through the samples at times x_i (frames relative to the anchor at 0).
std::vector<double> DerivativeWeights(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  const int degree = std::min(2, n - 1);
  std::vector<double> weights(n, 0.0);
  if (degree < 1) return weights;
  Eigen::MatrixXd v(n, degree + 1);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d <= degree; ++d) v(i, d) = std::pow(x[i], d);
  }
  // w = V (V^T V)^-1 e1: the row of the least-squares solution giving the linear coefficient.
  const Eigen::MatrixXd gram = v.transpose() * v;
  const Eigen::VectorXd e1 = Eigen::VectorXd::Unit(degree + 1, 1);
  const Eigen::VectorXd w = v * gram.ldlt().solve(e1);
  for (int i = 0; i < n; ++i) weights[i] = w[i];
  return weights;
}

struct Side {
  int anchor;                   // the kept frame the bridge starts or ends at
  std::vector<int> frames;      // its context frames
  std::vector<double> weights;  // derivative weights at the anchor, per context frame
};

Side MakeSide(int anchor, int count, int direction) {
  Side side{anchor, {}, {}};
  std::vector<double> x;
  for (int i = 0; i < count; ++i) {
    side.frames.push_back(anchor + direction * i);
    x.push_back(double(direction * i));
  }
  side.weights = DerivativeWeights(x);
  return side;
}

Eigen::Vector3d RootVelocity(const Motion& m, const Side& side) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < side.frames.size(); ++i) {
    v += side.weights[i] * m.root_positions[side.frames[i]];
  }
  return v;
}

// Body-frame velocity at the anchor (Log units per frame): the derivative at the anchor of the
// context's rotations seen from the anchor, log(q_anchor^-1 q).
Eigen::Vector3d RotationVelocity(const Motion& m, const Side& side, int joint) {
  const Eigen::Quaterniond& anchor = m.Rotation(side.anchor, joint);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < side.frames.size(); ++i) {
    v += side.weights[i] * Log(Canonical(anchor.conjugate() * m.Rotation(side.frames[i], joint)));
  }
  return v;
}

}  // namespace

void BlendTransition(Motion* motion, int junction, const TransitionSettings& settings) {
  Require(settings.blend_frames >= 1 && settings.context_before >= 1 && settings.context_after >= 1,
          ErrorKind::kInvalidInput, "transition: blend and context lengths must be at least 1");
  const int n = motion->FrameCount();
  Require(junction >= 0 && junction < n, ErrorKind::kInvalidInput,
          "transition: junction " + std::to_string(junction) + " is outside a motion of " +
              std::to_string(n) + " frames");
  const int first = junction - settings.blend_frames / 2;
  const int last = first + settings.blend_frames - 1;
  if (first < 1 || last > n - 2) return;  // no kept frame on one side
  const Side before = MakeSide(first - 1, std::min(settings.context_before, first), -1);
  const Side after = MakeSide(last + 1, std::min(settings.context_after, n - 1 - last), +1);
  const double gap = after.anchor - before.anchor;  // frames the bridge spans

  const Eigen::Vector3d p0 = motion->root_positions[before.anchor];
  const Eigen::Vector3d p1 = motion->root_positions[after.anchor];
  const Eigen::Vector3d m0 = gap * RootVelocity(*motion, before);
  const Eigen::Vector3d m1 = gap * RootVelocity(*motion, after);
  for (int f = first; f <= last; ++f) {
    motion->root_positions[f] = Hermite(p0, m0, p1, m1, (f - before.anchor) / gap);
  }
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Quaterniond q0 = motion->Rotation(before.anchor, j);
    const Eigen::Quaterniond q1 = SameHemisphere(motion->Rotation(after.anchor, j), q0);
    const Eigen::Vector3d w0 = gap * RotationVelocity(*motion, before, j);
    const Eigen::Vector3d w1 = gap * RotationVelocity(*motion, after, j);
    for (int f = first; f <= last; ++f) {
      motion->Rotation(f, j) = QuaternionHermite(q0, w0, q1, w1, (f - before.anchor) / gap);
    }
  }
}

void Inertialize(Motion* motion, int junction, int end, double half_life) {
  const int n = motion->FrameCount();
  Require(half_life > 0 && std::isfinite(half_life), ErrorKind::kInvalidInput,
          "inertialization: the half-life must be > 0 frames");
  Require(junction >= 0 && junction < n && end <= n, ErrorKind::kInvalidInput,
          "inertialization: junction " + std::to_string(junction) + " or end " +
              std::to_string(end) + " is outside a motion of " + std::to_string(n) + " frames");
  if (junction < 2 || junction + 1 >= n || end <= junction) return;
  const double y = 2.0 * std::log(2.0) / half_life;
  const auto decay = [y](const Eigen::Vector3d& x0, const Eigen::Vector3d& v0, double t) {
    return std::exp(-y * t) * (x0 + (v0 + y * x0) * t);
  };
  const int a = junction - 2, b = junction - 1, in = junction, in_next = junction + 1;
  std::vector<Eigen::Vector3d>& root = motion->root_positions;
  const Eigen::Vector3d out_velocity = root[b] - root[a];
  const Eigen::Vector3d root_x0 = root[b] + out_velocity - root[in];
  const Eigen::Vector3d root_v0 = out_velocity - (root[in_next] - root[in]);
  for (int f = junction; f < end; ++f) root[f] += decay(root_x0, root_v0, f - junction);
  for (int j = 0; j < kJointCount; ++j) {
    // Angular velocities as left rotation vectors per frame (2 Log: Log is half the angle).
    const Eigen::Quaterniond qa = motion->Rotation(a, j), qb = motion->Rotation(b, j);
    const Eigen::Quaterniond qi = motion->Rotation(in, j), qn = motion->Rotation(in_next, j);
    const Eigen::Quaterniond out_step = Canonical(qb * qa.conjugate());
    const Eigen::Quaterniond extrapolated = out_step * qb;
    const Eigen::Vector3d x0 = 2.0 * Log(Canonical(extrapolated * qi.conjugate()));
    const Eigen::Vector3d v0 = 2.0 * Log(out_step) - 2.0 * Log(Canonical(qn * qi.conjugate()));
    for (int f = junction; f < end; ++f) {
      const Eigen::Vector3d offset = decay(x0, v0, f - junction);
      motion->Rotation(f, j) = (Exp(0.5 * offset) * motion->Rotation(f, j)).normalized();
    }
  }
}

}  // namespace choreo::motion
