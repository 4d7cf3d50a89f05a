#include <gtest/gtest.h>

#include <cmath>

#include "storage/smpl_pickle.h"
#include "tests/support/test_support.h"

namespace choreo::storage {
namespace {

SmplPickle SamplePickle(int frames) {
  SmplPickle p;
  p.frames = frames;
  p.scaling = 93.5;
  p.loss = 2.25;
  for (int i = 0; i < frames * 72; ++i) p.poses.push_back(std::sin(0.1 * i));
  for (int i = 0; i < frames * 3; ++i) p.trans.push_back(10.0 * std::cos(0.3 * i));
  return p;
}

TEST(SmplPickleWriter, LoadsInPythonWithTheAistKeysShapesAndDtypes) {
  const std::string path = testing::ScratchDir() + "/motion.pkl";
  const SmplPickle p = SamplePickle(300);  // > 255 bytes of data per array: BINBYTES
  WriteSmplPickle(path, p);
  const std::string script =
      "import pickle, numpy as np, sys\n"
      "d = pickle.load(open(sys.argv[1], 'rb'))\n"
      "assert sorted(d) == ['smpl_loss', 'smpl_poses', 'smpl_scaling', 'smpl_trans'], sorted(d)\n"
      "assert d['smpl_poses'].shape == (300, 72) and d['smpl_poses'].dtype == np.float32\n"
      "assert d['smpl_trans'].shape == (300, 3) and d['smpl_trans'].dtype == np.float32\n"
      "assert d['smpl_scaling'].shape == (1,) and d['smpl_scaling'].dtype == np.float32\n"
      "assert d['smpl_poses'].flags['C_CONTIGUOUS']\n"
      "i = np.arange(300 * 72)\n"
      "assert np.allclose(d['smpl_poses'].ravel(), np.sin(0.1 * i), atol=1e-6)\n"
      "assert abs(float(d['smpl_scaling'][0]) - 93.5) < 1e-6 and d['smpl_loss'] == 2.25\n"
      "print('ok')\n";
  const auto result = testing::RunPython(script, {path});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_EQ(result.out, "ok\n");
}

TEST(SmplPickleWriter, TinyArraysUseShortBytes) {
  const std::string bytes = SerializeSmplPickle(SamplePickle(0));
  EXPECT_EQ(bytes.substr(0, 2), std::string("\x80\x04", 2));
  EXPECT_EQ(bytes.back(), '.');
}

TEST(SmplPickleWriter, MotionConversionDividesByScaling) {
  SmplPickle p = SamplePickle(2);
  const motion::Motion m = MotionFromSmpl(p);
  EXPECT_NEAR(m.root_positions[1].x(), p.trans[3] / 93.5, 1e-12);
  const SmplPickle back = SmplFromMotion(m, 93.5);
  for (std::size_t i = 0; i < p.trans.size(); ++i) EXPECT_NEAR(back.trans[i], p.trans[i], 1e-9);
}

}  // namespace
}  // namespace choreo::storage
