#include "storage/bvh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/motion/quaternion.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

using motion::kJointCount;

constexpr std::size_t kMaxBvhJoints = 4096;
constexpr std::uint64_t kMaxBvhBytes = std::uint64_t{4} << 30;

enum Channel { kXPos, kYPos, kZPos, kXRot, kYRot, kZRot };

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into the file's joints
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;
  int first_channel = 0;  // column of its first channel in a frame
  int line = 0;
};

bool SameWord(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  BvhFile Run() {
    ParseHierarchy();
    ParseMotionHeader();
    ParseFrames();
    return ToSmpl();
  }

 private:
  [[noreturn]] void Fail(const std::string& what, int line = -1) const {
    throw Error(ErrorKind::kFormat, name_ + ":" + std::to_string(line < 0 ? line_ : line) +
                                        ": not a readable BVH file: " + what);
  }
  [[noreturn]] void NotSmpl(const std::string& what) const {
    throw Error(ErrorKind::kInvalidInput,
                name_ + ": the BVH skeleton is not the SMPL 24-joint skeleton: " + what);
  }

  // The next line with content (not blank, not a '#' comment), or false at the end.
  bool NextLine(std::vector<std::string_view>* words) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      const std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      *words = Words(line);
      if (!words->empty() && (*words)[0][0] != '#') return true;
    }
    return false;
  }
  std::vector<std::string_view> RequireLine(const char* what) {
    std::vector<std::string_view> words;
    if (!NextLine(&words)) Fail(std::string("file ends before ") + what + " (truncated?)");
    return words;
  }

  double Number(std::string_view word) const {
    double v = 0;
    const char* begin = word.data();
    if (!word.empty() && word[0] == '+') ++begin;
    const auto [end, error] = std::from_chars(begin, word.data() + word.size(), v);
    if (error != std::errc() || end != word.data() + word.size() || !std::isfinite(v)) {
      Fail("'" + std::string(word) + "' is not a finite number");
    }
    return v;
  }

  void ParseHierarchy() {
    auto words = RequireLine("HIERARCHY");
    if (!SameWord(words[0], "HIERARCHY")) Fail("does not start with HIERARCHY");
    std::vector<int> open;  // joints whose '{' is open; -1 for an End Site
    int pending = -2;       // a joint (or -1: End Site) declared, waiting for its '{'
    int channel_count = 0;
    while (true) {
      words = RequireLine("MOTION");
      const std::string_view key = words[0];
      const bool brace_at_end = words.size() > 1 && words.back() == "{";
      if (brace_at_end) words.pop_back();
      if (SameWord(key, "ROOT") || SameWord(key, "JOINT")) {
        if (pending != -2) Fail("a joint without its '{'");
        if (SameWord(key, "ROOT") != open.empty()) {
          Fail(open.empty() ? "JOINT outside a ROOT" : "ROOT inside another joint");
        }
        if (SameWord(key, "ROOT") && !joints_.empty()) Fail("more than one ROOT");
        if (words.size() < 2) Fail("joint without a name");
        if (joints_.size() >= kMaxBvhJoints) Fail("more than 4096 joints");
        if (!open.empty() && open.back() < 0) Fail("a joint inside an End Site");
        BvhJoint joint;
        for (std::size_t i = 1; i < words.size(); ++i) {
          joint.name += (i > 1 ? " " : "") + std::string(words[i]);
        }
        joint.parent = open.empty() ? -1 : open.back();
        joint.line = line_;
        joints_.push_back(std::move(joint));
        pending = static_cast<int>(joints_.size()) - 1;
      } else if (SameWord(key, "End")) {
        if (pending != -2 || open.empty()) Fail("End Site outside a joint");
        pending = -1;
      } else if (key == "{") {
        if (pending == -2) Fail("'{' without a joint");
        open.push_back(pending);
        pending = -2;
        continue;
      } else if (key == "}") {
        if (open.empty() || pending != -2) Fail("unbalanced '}'");
        open.pop_back();
      } else if (SameWord(key, "OFFSET")) {
        if (open.empty() || pending != -2) Fail("OFFSET outside a joint");
        if (words.size() != 4) Fail("OFFSET needs 3 numbers");
        const Eigen::Vector3d offset(Number(words[1]), Number(words[2]), Number(words[3]));
        if (open.back() >= 0) joints_[open.back()].offset = offset;
      } else if (SameWord(key, "CHANNELS")) {
        if (open.empty() || open.back() < 0 || pending != -2) Fail("CHANNELS outside a joint");
        BvhJoint& joint = joints_[open.back()];
        if (!joint.channels.empty()) Fail("a second CHANNELS line for '" + joint.name + "'");
        if (words.size() < 2) Fail("CHANNELS without a count");
        const double count = Number(words[1]);
        if (count != std::floor(count) || count < 0 || count > 6 ||
            words.size() != 2 + static_cast<std::size_t>(count)) {
          Fail("CHANNELS count does not match the channels listed");
        }
        for (std::size_t i = 2; i < words.size(); ++i) {
          static const char* names[] = {"Xposition", "Yposition", "Zposition",
                                        "Xrotation", "Yrotation", "Zrotation"};
          int found = -1;
          for (int c = 0; c < 6; ++c) {
            if (SameWord(words[i], names[c])) found = c;
          }
          if (found < 0) Fail("unknown channel '" + std::string(words[i]) + "'");
          if (std::count(joint.channels.begin(), joint.channels.end(), Channel(found))) {
            Fail("channel '" + std::string(words[i]) + "' listed twice");
          }
          joint.channels.push_back(Channel(found));
        }
        joint.first_channel = channel_count;
        channel_count += static_cast<int>(joint.channels.size());
      } else if (SameWord(key, "MOTION")) {
        if (!open.empty() || pending != -2) Fail("MOTION before the hierarchy is closed");
        if (joints_.empty()) Fail("no joints");
        break;
      } else {
        Fail("unexpected '" + std::string(key) + "'");
      }
      if (brace_at_end) {
        if (pending == -2) Fail("'{' without a joint");
        open.push_back(pending);
        pending = -2;
      }
    }
    channel_count_ = channel_count;
  }

  void ParseMotionHeader() {
    auto words = RequireLine("Frames:");
    if (words.size() != 2 || !SameWord(words[0], "Frames:")) Fail("expected 'Frames: <count>'");
    const double frames = Number(words[1]);
    if (frames < 0 || frames != std::floor(frames) || frames > 1e9) {
      Fail("bad frame count '" + std::string(words[1]) + "'");
    }
    frames_ = static_cast<std::int64_t>(frames);
    words = RequireLine("Frame Time:");
    if (words.size() != 3 || !SameWord(words[0], "Frame") || !SameWord(words[1], "Time:")) {
      Fail("expected 'Frame Time: <seconds>'");
    }
    frame_time_ = Number(words[2]);
    if (!(frame_time_ > 0)) Fail("frame time must be positive");
  }

  void ParseFrames() {
    const std::uint64_t expected = std::uint64_t(frames_) * std::uint64_t(channel_count_);
    // Every value takes at least one character and one separator: refuse a count the rest of the
    // file cannot hold before allocating for it.
    if (expected > (text_.size() - std::min(pos_, text_.size()) + 1) / 2) {
      Fail("declares " + std::to_string(frames_) + " frames of " + std::to_string(channel_count_) +
           " channels, more than the rest of the file can hold (truncated?)");
    }
    values_.reserve(expected);
    const int header_line = line_;
    std::vector<std::string_view> words;
    while (NextLine(&words)) {
      for (std::string_view w : words) {
        if (values_.size() == expected)
          Fail("more values than " + std::to_string(frames_) + " frames");
        values_.push_back(Number(w));
      }
    }
    if (values_.size() != expected) {
      Fail("expected " + std::to_string(frames_) + " frames of " + std::to_string(channel_count_) +
               " values, found " + std::to_string(values_.size()) + " values (truncated?)",
           header_line);
    }
  }

  BvhFile ToSmpl() {
    BvhFile out;
    // Map the file's joints onto SMPL's by name, and check the topology.
    if (joints_.size() != kJointCount) {
      NotSmpl(std::to_string(joints_.size()) + " joints, SMPL has 24");
    }
    std::array<int, kJointCount> file_of{};  // SMPL joint -> file joint
    file_of.fill(-1);
    std::vector<int> smpl_of(joints_.size());
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const int j = motion::FindJointAnyName(joints_[i].name);
      if (j < 0)
        NotSmpl("joint '" + joints_[i].name + "' (line " + std::to_string(joints_[i].line) +
                ") is not an SMPL joint name");
      if (file_of[j] >= 0) NotSmpl("joint '" + joints_[i].name + "' appears twice");
      file_of[j] = static_cast<int>(i);
      smpl_of[i] = j;
    }
    for (int j = 0; j < kJointCount; ++j) {
      const int parent = joints_[file_of[j]].parent;
      const int expected = motion::JointParents()[j];
      if ((parent < 0 ? -1 : smpl_of[parent]) != expected) {
        NotSmpl("joint '" + joints_[file_of[j]].name + "' should be a child of " +
                (expected < 0 ? std::string("nothing (the root)")
                              : "'" + std::string(motion::JointNames()[expected]) + "'"));
      }
      out.offsets[j] = joints_[file_of[j]].offset;
    }
    for (std::size_t i = 1; i < joints_.size(); ++i) {
      for (Channel c : joints_[i].channels) {
        if (c <= kZPos) {
          out.warnings.push_back("position channels of joint '" + joints_[i].name +
                                 "' are ignored (choreo uses one rest skeleton)");
          break;
        }
      }
    }
    // The unit: the median ratio of the file's bone lengths to choreo's, so that a few bones of
    // another length do not rescale the rest (centimetre files give 100).
    std::vector<double> ratios;
    for (int j = 1; j < kJointCount; ++j)
      ratios.push_back(out.offsets[j].norm() / motion::BoneLength(j));
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    out.unit_scale = ratios[ratios.size() / 2];
    if (!(out.unit_scale > 0)) NotSmpl("most bones have length zero");
    if (std::abs(out.unit_scale - 1.0) < 1e-3) out.unit_scale = 1.0;  // our own files: exact

    motion::Motion& m = out.motion;
    const double fps = 1.0 / frame_time_;
    m.fps = std::abs(fps - std::round(fps)) < 1e-3 * fps ? std::round(fps) : fps;
    m.Resize(static_cast<int>(frames_));
    const BvhJoint& root = joints_[file_of[0]];
    for (std::int64_t f = 0; f < frames_; ++f) {
      const double* row = values_.data() + f * channel_count_;
      // Position channels are the root's absolute position (as Blender reads them); without
      // them the root stays at its offset.
      Eigen::Vector3d position = root.offset;
      for (std::size_t c = 0; c < root.channels.size(); ++c) {
        if (root.channels[c] <= kZPos) position[root.channels[c]] = row[root.first_channel + c];
      }
      m.root_positions[f] = position / out.unit_scale;
      for (int j = 0; j < kJointCount; ++j) {
        const BvhJoint& joint = joints_[file_of[j]];
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
          const Channel channel = joint.channels[c];
          if (channel <= kZPos) continue;
          const double angle = row[joint.first_channel + c] * (M_PI / 180.0);
          const Eigen::Vector3d axis = Eigen::Vector3d::Unit(channel - kXRot);
          q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
        }
        m.Rotation(static_cast<int>(f), j) = q.normalized();
      }
    }
    return out;
  }

  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 0;
  std::vector<BvhJoint> joints_;
  int channel_count_ = 0;
  std::int64_t frames_ = 0;
  double frame_time_ = 0;
  std::vector<double> values_;
};

// Angles (z, y, x) with R = Rz(z) Ry(y) Rx(x), the solution nearest `previous` (radians).
Eigen::Vector3d EulerZyx(const Eigen::Quaterniond& q, const Eigen::Vector3d& previous) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const double cy = std::hypot(r(0, 0), r(1, 0));
  Eigen::Vector3d a;
  if (cy > 1e-9) {
    a = {std::atan2(r(1, 0), r(0, 0)), std::atan2(-r(2, 0), cy), std::atan2(r(2, 1), r(2, 2))};
  } else {  // gimbal lock: only z - x (or z + x) is defined; keep z where it was
    const double y = std::atan2(-r(2, 0), cy);
    const double z = previous.x();
    // R = Rz(z) Ry(+-90) Rx(x): solve x from the remaining matrix Rz(z)^T R.
    const Eigen::Matrix3d rest =
        Eigen::AngleAxisd(-z, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r;
    a = {z, y, std::atan2(-rest(1, 2), rest(1, 1))};
  }
  const Eigen::Vector3d alternative(a.x() + M_PI, M_PI - a.y(), a.z() + M_PI);
  Eigen::Vector3d best;
  double best_distance = 1e300;
  for (Eigen::Vector3d candidate : {a, alternative}) {
    for (int k = 0; k < 3; ++k) {
      candidate[k] += 2 * M_PI * std::round((previous[k] - candidate[k]) / (2 * M_PI));
    }
    const double distance = (candidate - previous).squaredNorm();
    if (distance < best_distance) best_distance = distance, best = candidate;
  }
  return best;
}

// Room AppendFixed6 needs for one value: "%.6f" of |value| < 1e300, sign, separator.
constexpr std::size_t kMaxFixed6Chars = 320;

__extension__ typedef unsigned __int128 Uint128;

// Writes " " (if `space`) and `value` as "%.6f" prints it, byte for byte: exactly rounded to
// nearest, ties to even (checked against glibc on 15 million values); returns the end. The
// integer path covers |value| < 2^43; larger values and NaN/Inf go through snprintf.
char* AppendFixed6(char* at, double value, bool space) {
  if (space) *at++ = ' ';
  if (!(std::abs(value) < 0x1p43)) {
    return at + std::snprintf(at, kMaxFixed6Chars - 1, "%.6f", value);
  }
  if (std::signbit(value)) *at++ = '-';
  // |value| = m 2^-shift from its bits (frexp and ldexp were library calls per value).
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction_bits = bits & ((std::uint64_t{1} << 52) - 1);
  const std::uint64_t m = biased == 0 ? fraction_bits : fraction_bits | (std::uint64_t{1} << 52);
  const int shift = biased == 0 ? 1074 : 1075 - biased;  // >= 10
  std::uint64_t micro = 0;                               // round(value 10^6)
  if (shift < 128) {
    const Uint128 scaled = static_cast<Uint128>(m) * 1000000u;
    Uint128 q = scaled >> shift;
    const Uint128 rest = scaled - (q << shift);
    const Uint128 half = static_cast<Uint128>(1) << (shift - 1);
    if (rest > half || (rest == half && (q & 1))) ++q;
    micro = static_cast<std::uint64_t>(q);
  }
  // Digits two at a time from a table (a division per digit was the formatter's largest cost).
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char digits[24];
  char* first = digits + sizeof digits;
  std::uint64_t whole = micro / 1000000;
  while (whole >= 100) {
    first -= 2;
    std::memcpy(first, kPairs + 2 * (whole % 100), 2);
    whole /= 100;
  }
  if (whole >= 10) {
    first -= 2;
    std::memcpy(first, kPairs + 2 * whole, 2);
  } else {
    *--first = static_cast<char>('0' + whole);
  }
  const std::size_t whole_digits = static_cast<std::size_t>(digits + sizeof digits - first);
  std::memcpy(at, first, whole_digits);
  at += whole_digits;
  *at++ = '.';
  const auto fraction = static_cast<std::uint32_t>(micro % 1000000);
  std::memcpy(at, kPairs + 2 * (fraction / 10000), 2);
  std::memcpy(at + 2, kPairs + 2 * (fraction / 100 % 100), 2);
  std::memcpy(at + 4, kPairs + 2 * (fraction % 100), 2);
  return at + 6;
}

void AppendLine(std::string* out, int depth, const std::string& line) {
  out->append(std::size_t(2 * depth), ' ');
  *out += line;
  *out += '\n';
}

std::string Format(const char* format, double a, double b, double c) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

void WriteJoint(std::string* out, int joint, int depth) {
  const auto& names = motion::SmplJointNames();
  const Eigen::Vector3d& offset = motion::RestOffsets()[joint];
  AppendLine(out, depth, std::string(joint == 0 ? "ROOT " : "JOINT ") + std::string(names[joint]));
  AppendLine(out, depth, "{");
  AppendLine(out, depth + 1, Format("OFFSET %.8f %.8f %.8f", offset.x(), offset.y(), offset.z()));
  AppendLine(out, depth + 1,
             joint == 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"
                        : "CHANNELS 3 Zrotation Yrotation Xrotation");
  bool leaf = true;
  for (int child = joint + 1; child < kJointCount; ++child) {
    if (motion::JointParents()[child] == joint) {
      WriteJoint(out, child, depth + 1);
      leaf = false;
    }
  }
  if (leaf) {
    const Eigen::Vector3d end = 0.5 * offset;
    AppendLine(out, depth + 1, "End Site");
    AppendLine(out, depth + 1, "{");
    AppendLine(out, depth + 2, Format("OFFSET %.8f %.8f %.8f", end.x(), end.y(), end.z()));
    AppendLine(out, depth + 1, "}");
  }
  AppendLine(out, depth, "}");
}

}  // namespace

BvhFile ParseBvh(std::string_view text, const std::string& name_for_errors) {
  return Parser(text, name_for_errors).Run();
}

BvhFile ReadBvhFile(const std::string& path) {
  return ParseBvh(ReadFile(path, kMaxBvhBytes), path);
}

motion::Motion ReadBvh(const std::string& path) {
  return ReadBvhFile(path).motion;
}

std::string SerializeBvh(const motion::Motion& m, const BvhWriteOptions& options) {
  std::string out = "HIERARCHY\n";
  if (options.header_comment) {
    out +=
        "# choreo SMPL 24-joint skeleton. Y up, facing +Z, units: metres. Rotations in degrees, "
        "channel order = multiplication order: R = Rz * Ry * Rx (column vectors).\n";
  }
  WriteJoint(&out, 0, 0);
  out += "MOTION\nFrames: " + std::to_string(m.FrameCount()) + "\n";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "Frame Time: %.12g\n", 1.0 / m.fps);
  out += buffer;
  // File order of the joints: depth first, as WriteJoint wrote them.
  std::vector<int> order;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (int child = kJointCount - 1; child > j; --child) {
      if (motion::JointParents()[child] == j) stack.push_back(child);
    }
  }
  std::vector<Eigen::Vector3d> previous(kJointCount, Eigen::Vector3d::Zero());
  // Each frame's line into one buffer, each value by AppendFixed6 (snprintf's locale and format
  // parsing were most of the writing time).
  std::vector<char> line((3 + 3 * kJointCount) * kMaxFixed6Chars);
  out.reserve(out.size() + std::size_t(m.FrameCount()) * (3 + 3 * kJointCount) * 11);
  for (int f = 0; f < m.FrameCount(); ++f) {
    char* at = line.data();
    const Eigen::Vector3d& root = m.root_positions[f];
    for (int k = 0; k < 3; ++k) at = AppendFixed6(at, root[k], k > 0);
    for (int j : order) {
      previous[j] = EulerZyx(m.Rotation(f, j), previous[j]);
      const Eigen::Vector3d degrees = previous[j] * (180.0 / M_PI);
      for (int k = 0; k < 3; ++k) at = AppendFixed6(at, degrees[k], true);
    }
    *at++ = '\n';
    out.append(line.data(), at);
  }
  return out;
}

void WriteBvh(const std::string& path, const motion::Motion& motion,
              const BvhWriteOptions& options) {
  WriteFileAtomically(path, SerializeBvh(motion, options));
}

}  // namespace choreo::storage
