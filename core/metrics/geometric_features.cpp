#include "core/metrics/geometric_features.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "core/metrics/joint_input.h"

namespace choreo::metrics {

void GeometricSettings::Validate() const {
  Require(
      std::isfinite(velocity_fps) && velocity_fps > 0 && velocity_fps <= 1000, ErrorKind::kUsage,
      "geometric features: velocity fps must be in (0, 1000], got " + std::to_string(velocity_fps));
}

BodyScale ManualFeatureBodyScale() {
  // Rest-pose joint coordinates hard-coded in manual.py (lshoulder, lelbow, rshoulder, lhip, rhip).
  const Eigen::Vector3d lshoulder(1.99113488e-01, 2.36807942e-01, -1.80702247e-02);
  const Eigen::Vector3d lelbow(4.54445392e-01, 2.21158922e-01, -4.10167128e-02);
  const Eigen::Vector3d rshoulder(-1.91692337e-01, 2.36928746e-01, -1.23055102e-02);
  const Eigen::Vector3d lhip(5.64076714e-02, -3.23069185e-01, 1.09197125e-02);
  const Eigen::Vector3d rhip(-6.24834076e-02, -3.31302464e-01, 1.50412619e-02);
  return {(lshoulder - lelbow).norm(), (lshoulder - rshoulder).norm(), (lhip - rhip).norm()};
}

namespace {

using Eigen::Vector3d;
using namespace motion;  // joint names

// Pseudo-joints of manual.py beside the 24 real ones.
enum Point : int { kZero = kJointCount, kYUnit, kMinusYUnit, kYMin };

// The current and previous frame of one evaluation step.
class Frames {
 public:
  Frames(const JointPositions& joints, int t) : joints_(joints), t_(t) {
    double y_min = joints.Frame(t)[1];
    for (int j = 1; j < kJointCount; ++j) y_min = std::min(y_min, joints.Frame(t)[3 * j + 1]);
    y_min_ = y_min;
  }
  Vector3d Now(int point) const {
    switch (point) {
      case kZero: return Vector3d::Zero();
      case kYUnit: return Vector3d::UnitY();
      case kMinusYUnit: return -Vector3d::UnitY();
      case kYMin: return Vector3d(0, y_min_, 0);
      default: return joints_.At(t_, point);
    }
  }
  // Only real joints have a previous position (as in manual.py).
  Vector3d Prev(int joint) const { return joints_.At(t_ - 1, joint); }

 private:
  const JointPositions& joints_;
  int t_;
  double y_min_ = 0;
};

// The primitive predicates of aist_plusplus/features/utils.py. Comparisons with NaN are false,
// as in numpy.
class Predicates {
 public:
  // manual.py divides by time_per_frame (rather than multiplying by the rate); so do we.
  Predicates(const Frames& f, double velocity_fps) : f_(f), time_per_frame_(1.0 / velocity_fps) {}

  // velocity_direction_above_threshold(j1, j1_prev, j2, j2_prev, j3, j3_prev): j4 is ignored.
  bool Move(int j1, int j2, int j3, int /*j4 ignored*/, double threshold) const {
    const Vector3d velocity = (f_.Now(j3) - f_.Now(j1)) - (f_.Prev(j3) - f_.Prev(j1));
    const Vector3d direction = f_.Now(j2) - f_.Now(j1);
    return velocity.dot(direction) / direction.norm() / time_per_frame_ > threshold;
  }
  // velocity_direction_above_threshold_normal(j1, j1_prev, j2, j3, j4, j4_prev).
  bool NormalMove(int j1, int j2, int j3, int j4, double threshold) const {
    const Vector3d velocity = (f_.Now(j4) - f_.Now(j1)) - (f_.Prev(j4) - f_.Prev(j1));
    const Vector3d direction = (f_.Now(j3) - f_.Now(j1)).cross(f_.Now(j2) - f_.Now(j1));
    return velocity.dot(direction) / direction.norm() / time_per_frame_ > threshold;
  }
  // distance_from_plane(a, b, c, p): signed distance of p from the plane through a, b, c.
  bool Plane(int a, int b, int c, int p, double threshold) const {
    const Vector3d normal = (f_.Now(c) - f_.Now(a)).cross(f_.Now(b) - f_.Now(a));
    return normal.dot(f_.Now(p) - f_.Now(a)) / normal.norm() > threshold;
  }
  // distance_from_plane_normal(n1, n2, a, p): the plane through a with normal n2 - n1.
  bool NormalPlane(int n1, int n2, int a, int p, double threshold) const {
    const Vector3d normal = f_.Now(n2) - f_.Now(n1);
    return normal.dot(f_.Now(p) - f_.Now(a)) / normal.norm() > threshold;
  }
  // angle_within_range: the angle (degrees) between j2 - j1 and k2 - k1 strictly inside (lo, hi).
  bool Angle(int j1, int j2, int k1, int k2, double lo, double hi) const {
    const Vector3d j = f_.Now(j2) - f_.Now(j1);
    const Vector3d k = f_.Now(k2) - f_.Now(k1);
    const double angle = std::acos(j.dot(k) / (j.norm() * k.norm())) * (180.0 / M_PI);
    return angle > lo && angle < hi;
  }
  // velocity_above_threshold: speed of one joint.
  bool Fast(int j, double threshold) const {
    return (f_.Now(j) - f_.Prev(j)).norm() / time_per_frame_ > threshold;
  }

 private:
  const Frames& f_;
  double time_per_frame_;
};

void EvaluateFrame(const Predicates& f, const BodyScale& b, int* counts) {
  const double hl = b.humerus, sw = b.shoulder_width, hw = b.hip_width;
  const bool fired[kGeometricFeatureDim] = {
      f.NormalMove(kNeck, kRightHip, kLeftHip, kRightWrist, 1.8 * hl),
      f.NormalMove(kNeck, kLeftHip, kRightHip, kLeftWrist, 1.8 * hl),
      f.NormalPlane(kChest, kNeck, kNeck, kRightWrist, 0.2 * hl),
      f.NormalPlane(kChest, kNeck, kNeck, kLeftWrist, 0.2 * hl),
      f.Move(kBelly, kChest, kChest, kRightWrist, 1.8 * hl),
      f.Move(kBelly, kChest, kChest, kLeftWrist, 1.8 * hl),
      f.Angle(kRightElbow, kRightShoulder, kRightElbow, kRightWrist, 0, 110),
      f.Angle(kLeftElbow, kLeftShoulder, kLeftElbow, kLeftWrist, 0, 110),
      f.NormalPlane(kLeftShoulder, kRightShoulder, kLeftWrist, kRightWrist, 2.5 * sw),
      f.Move(kLeftWrist, kRightWrist, kRightWrist, kLeftWrist, 1.4 * hl),
      f.Move(kRightWrist, kRoot, kLeftWrist, kRoot, 1.4 * hl),
      f.Move(kLeftWrist, kRoot, kRightWrist, kRoot, 1.4 * hl),
      f.Fast(kRightWrist, 2.5 * hl),
      f.Fast(kLeftWrist, 2.5 * hl),
      f.Plane(kRoot, kLeftHip, kLeftToes, kRightAnkle, 0.38 * hl),
      f.Plane(kRoot, kRightHip, kRightToes, kLeftAnkle, 0.38 * hl),
      f.NormalPlane(kZero, kYUnit, kYMin, kRightAnkle, 1.2 * hl),
      f.NormalPlane(kZero, kYUnit, kYMin, kLeftAnkle, 1.2 * hl),
      f.NormalPlane(kLeftHip, kRightHip, kLeftAnkle, kRightAnkle, 2.1 * hw),
      f.Angle(kRightKnee, kRightHip, kRightKnee, kRightAnkle, 0, 110),
      f.Angle(kLeftKnee, kLeftHip, kLeftKnee, kLeftAnkle, 0, 110),
      f.Fast(kRightAnkle, 2.5 * hl),
      f.Fast(kLeftAnkle, 2.5 * hl),
      f.Angle(kNeck, kRoot, kRightShoulder, kRightElbow, 25, 180),
      f.Angle(kNeck, kRoot, kLeftShoulder, kLeftElbow, 25, 180),
      f.Angle(kNeck, kRoot, kRightHip, kRightKnee, 50, 180),
      f.Angle(kNeck, kRoot, kLeftHip, kLeftKnee, 50, 180),
      f.Plane(kRightAnkle, kNeck, kLeftAnkle, kRoot, 0.5 * hl),
      f.Angle(kNeck, kRoot, kZero, kYUnit, 70, 110),
      f.NormalPlane(kZero, kMinusYUnit, kYMin, kRightWrist, -1.2 * hl),
      f.NormalPlane(kZero, kMinusYUnit, kYMin, kLeftWrist, -1.2 * hl),
      f.Fast(kRoot, 2.3 * hl),
  };
  for (int k = 0; k < kGeometricFeatureDim; ++k) counts[k] += fired[k] ? 1 : 0;
}

}  // namespace

GeometricFeatureVector GeometricFeatures(const JointPositions& joints,
                                         const GeometricSettings& settings) {
  settings.Validate();
  CheckJoints(joints, kGeometricMinFrames, "joint positions", "the geometric features");
  const BodyScale scale = ManualFeatureBodyScale();
  int counts[kGeometricFeatureDim] = {};
  for (int t = 1; t < joints.frames; ++t) {
    const Frames frames(joints, t);
    EvaluateFrame(Predicates(frames, settings.velocity_fps), scale, counts);
  }
  GeometricFeatureVector rates{};
  for (int k = 0; k < kGeometricFeatureDim; ++k) {
    rates[k] = double(counts[k]) / double(joints.frames - 1);
  }
  return rates;
}

}  // namespace choreo::metrics
