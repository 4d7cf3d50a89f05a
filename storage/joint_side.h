// Which side of the body a joint is on, so every picture of a dance colours left and right alike
// (left blue, right orange, spine grey in the HTML preview and the contact sheet).
#pragma once

#include "core/motion/skeleton.h"

namespace choreo::storage {

// 1 for the dancer's left, -1 for the right, 0 for the root, spine, neck and head.
inline int JointSide(int joint) {
  using namespace motion;
  switch (joint) {
    case kLeftHip:
    case kLeftKnee:
    case kLeftAnkle:
    case kLeftToes:
    case kLeftInnerShoulder:
    case kLeftShoulder:
    case kLeftElbow:
    case kLeftWrist:
    case kLeftHand: return 1;
    case kRightHip:
    case kRightKnee:
    case kRightAnkle:
    case kRightToes:
    case kRightInnerShoulder:
    case kRightShoulder:
    case kRightElbow:
    case kRightWrist:
    case kRightHand: return -1;
    default: return 0;
  }
}

}  // namespace choreo::storage
