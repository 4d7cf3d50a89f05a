#include "tests/support/motion_refs.h"

#include "tests/support/test_support.h"

namespace choreo::testing {

std::vector<ReferenceMotion> ReferenceMotions() {
  const std::string aist = SharedDir() + "/data/motions/aistpp/";
  return {
      {"gBR_sBM_cAll_d04_mBR2_ch08", aist + "gBR_sBM_cAll_d04_mBR2_ch08.pkl", 576, true},
      {"gBR_sBM_cAll_d06_mBR2_ch06", aist + "gBR_sBM_cAll_d06_mBR2_ch06.pkl", 576, true},
      {"gJS_sBM_cAll_d03_mJS2_ch07", aist + "gJS_sBM_cAll_d03_mJS2_ch07.pkl", 576, true},
      {"gJS_sFM_cAll_d02_mJS4_ch09", aist + "gJS_sFM_cAll_d02_mJS4_ch09.pkl", 1919, true},
      {"softcat_sample", SharedDir() + "/data/motions/other/softcat_sample.pkl", 127, false},
  };
}

std::string MotionRefsPath() {
  return SharedDir() + "/refs/motion/motion_refs.h5";
}

}  // namespace choreo::testing
