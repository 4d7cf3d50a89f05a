// The AIST++ pickle writer. It emits the same opcode structure numpy itself pickles an ndarray
// with (numpy.core.multiarray._reconstruct + BUILD with (version, shape, dtype, fortran, bytes)),
// without framing or memo, which protocol 4 makes optional.
#include <cstdint>
#include <cstring>

#include "core/error.h"
#include "core/motion/rotation.h"
#include "storage/file_util.h"
#include "storage/smpl_pickle.h"

namespace choreo::storage {
namespace {

class PickleWriter {
 public:
  void Proto() { Op(0x80), Byte(4); }
  void Stop() { Op('.'); }
  void EmptyDict() { Op('}'); }
  void Mark() { Op('('); }
  void SetItems() { Op('u'); }
  void Tuple() { Op('t'); }
  void Reduce() { Op('R'); }
  void Build() { Op('b'); }
  void None() { Op('N'); }
  void False() { Op(0x89); }
  void String(const std::string& s) {
    Require(s.size() < 256, ErrorKind::kInternal, "pickle string too long");
    Op(0x8c), Byte(static_cast<std::uint8_t>(s.size()));
    out_ += s;
  }
  void Global(const std::string& module, const std::string& name) {
    String(module), String(name), Op(0x93);  // STACK_GLOBAL
  }
  void Int(std::int64_t v) {
    if (v >= 0 && v < 256) {
      Op('K'), Byte(static_cast<std::uint8_t>(v));
    } else {
      Require(v >= INT32_MIN && v <= INT32_MAX, ErrorKind::kInternal, "pickle int too large");
      Op('J');
      Little(static_cast<std::uint32_t>(static_cast<std::int32_t>(v)), 4);
    }
  }
  void Float(double v) {  // BINFLOAT: big-endian IEEE double
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    Op('G');
    for (int i = 7; i >= 0; --i) Byte(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  void Bytes(const std::string& data) {
    if (data.size() < 256) {
      Op('C'), Byte(static_cast<std::uint8_t>(data.size()));
    } else if (data.size() <= 0xffffffffu) {
      Op('B'), Little(data.size(), 4);
    } else {
      Op(0x8e), Little(data.size(), 8);
    }
    out_ += data;
  }
  // A C-order little-endian float32 ndarray of the given shape.
  void Float32Array(const std::vector<double>& values, const std::vector<std::int64_t>& shape) {
    Global("numpy.core.multiarray", "_reconstruct");
    Global("numpy", "ndarray");
    Int(0), Op(0x85);  // (0,)
    Bytes("b"), Op(0x87), Reduce();
    Mark();
    Int(1);
    Mark();
    for (std::int64_t d : shape) Int(d);
    Tuple();
    Global("numpy", "dtype");
    String("f4"), Int(0), Int(1), Op(0x87), Reduce();
    Mark(), Int(3), String("<"), None(), None(), None(), Int(-1), Int(-1), Int(0), Tuple(), Build();
    False();
    std::string raw(values.size() * 4, '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
      const float f = static_cast<float>(values[i]);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      for (int b = 0; b < 4; ++b) raw[4 * i + b] = static_cast<char>(bits >> (8 * b));
    }
    Bytes(raw);
    Tuple(), Build();
  }
  const std::string& bytes() const { return out_; }

 private:
  void Op(int code) { out_ += static_cast<char>(code); }
  void Byte(std::uint8_t b) { out_ += static_cast<char>(b); }
  void Little(std::uint64_t v, int size) {
    for (int i = 0; i < size; ++i) Byte(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::string out_;
};

}  // namespace

std::string SerializeSmplPickle(const SmplPickle& pickle) {
  Require(pickle.poses.size() == std::size_t(pickle.frames) * 72 &&
              pickle.trans.size() == std::size_t(pickle.frames) * 3,
          ErrorKind::kInternal, "SmplPickle arrays do not match its frame count");
  PickleWriter w;
  w.Proto();
  w.EmptyDict();
  w.Mark();
  w.String("smpl_loss");
  w.Float(pickle.loss.value_or(0.0));
  w.String("smpl_poses");
  w.Float32Array(pickle.poses, {pickle.frames, 72});
  w.String("smpl_scaling");
  w.Float32Array({pickle.scaling.value_or(1.0)}, {1});
  w.String("smpl_trans");
  w.Float32Array(pickle.trans, {pickle.frames, 3});
  w.SetItems();
  w.Stop();
  return w.bytes();
}

void WriteSmplPickle(const std::string& path, const SmplPickle& pickle) {
  WriteFileAtomically(path, SerializeSmplPickle(pickle));
}

motion::Motion MotionFromSmpl(const SmplPickle& pickle, double fps) {
  motion::Motion m;
  m.fps = fps;
  m.Resize(pickle.frames);
  const double scaling = pickle.scaling.value_or(1.0);
  Require(scaling != 0.0, ErrorKind::kInvalidInput, "smpl_scaling is zero");
  for (int f = 0; f < pickle.frames; ++f) {
    const double* t = &pickle.trans[std::size_t(f) * 3];
    m.root_positions[f] = Eigen::Vector3d(t[0], t[1], t[2]) / scaling;
    for (int j = 0; j < motion::kJointCount; ++j) {
      const double* a = &pickle.poses[std::size_t(f) * 72 + 3 * j];
      m.Rotation(f, j) = motion::QuaternionFromAxisAngle(Eigen::Vector3d(a[0], a[1], a[2]));
    }
  }
  return m;
}

SmplPickle SmplFromMotion(const motion::Motion& m, double scaling) {
  SmplPickle p;
  p.frames = m.FrameCount();
  p.scaling = scaling;
  p.loss = 0.0;
  p.poses.resize(std::size_t(p.frames) * 72);
  p.trans.resize(std::size_t(p.frames) * 3);
  for (int f = 0; f < p.frames; ++f) {
    for (int k = 0; k < 3; ++k) p.trans[std::size_t(f) * 3 + k] = m.root_positions[f][k] * scaling;
    for (int j = 0; j < motion::kJointCount; ++j) {
      const Eigen::Vector3d a = motion::AxisAngleFromQuaternion(m.Rotation(f, j));
      for (int k = 0; k < 3; ++k) p.poses[std::size_t(f) * 72 + 3 * j + k] = a[k];
    }
  }
  return p;
}

}  // namespace choreo::storage
