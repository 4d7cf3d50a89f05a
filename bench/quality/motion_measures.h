// The quality suite's measures of how a set of dances moves, beside the published metrics:
// how fast the joints and the hands move (against the database's dances) and how far the pelvis
// strays from where it started (a stitched dance must stay on its floor).
#pragma once

#include <vector>

#include "core/motion/motion.h"

namespace choreo::bench {

// Of one dance (FK joint positions, metres, y up).
struct MotionMeasures {
  double joint_speed_sum = 0.0;  // sum over frame steps and joints of |p[t+1] - p[t]| * fps
  long long joint_speed_count = 0;
  std::vector<float> hand_speeds;    // both hands' speed at every frame step, m/s
  std::vector<float> step_speeds;    // the mean speed of the joints at every frame step, m/s
  double pelvis_max_distance = 0.0;  // farthest horizontal distance of the pelvis from frame 0, m
};
MotionMeasures MeasureMotion(const motion::JointPositions& joints, double fps);

// Of a set of dances.
struct MotionSummary {
  int dances = 0;
  double mean_joint_speed = 0.0;  // m/s, over every frame step and joint of every dance
  double hand_p99_speed = 0.0;    // m/s, the 99th percentile of the pooled hand speeds
  double pelvis_max_distance = 0.0, pelvis_median_distance = 0.0;  // over the dances, m
};
MotionSummary SummarizeMotions(const std::vector<MotionMeasures>& dances);

// Frames [first, last] of database dance `track`, played over `output_frames` frames of a
// generated dance.
struct SourceSpan {
  int track = -1;
  int first = 0, last = 0;
  int output_frames = 0;
};
// The mean joint speed the spans have in their sources (`database`, indexed by track), each
// weighted by its output frames: the speed the generated dance would have if every segment were
// played at its danced speed. 0 if no span has a frame step.
double SourceSpeed(const std::vector<SourceSpan>& spans,
                   const std::vector<MotionMeasures>& database);

// numpy.percentile with linear interpolation of unsorted `values` (p in [0, 100]); 0 if empty.
double PercentileOf(std::vector<double> values, double p);

}  // namespace choreo::bench
