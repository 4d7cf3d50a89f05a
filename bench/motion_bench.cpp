// bench_motion: forward kinematics, the batched D_pose kernel, the time-warp and the motion
// writers. Prints a
// table of medians over several runs: wall time, process CPU time, items per wall second and per
// CPU second (per core), and the per-core ratio to a baseline measured in the same run.
//   bench_motion [--runs N] [--quick]
// Targets: FK of an hour of 60 fps motion (216,000 frames) in under a second; the
// all-pairs D_pose kernel at >= 100 million pose pairs per second per core; a 5-minute dance
// (18,000 frames) exported to .glb in under 50 ms, the file under 8 MB.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/motion/forward_kinematics.h"
#include "core/motion/pose_alignment.h"
#include "core/motion/pose_distance.h"
#include "core/motion/resample.h"
#include "core/parallel.h"
#include "core/util/median.h"
#include "core/util/random.h"
#include "core/util/timing.h"
#include "storage/bvh.h"
#include "storage/gltf.h"
#include "storage/motion_io.h"

namespace {

using choreo::util::Median;

using namespace choreo;
using namespace choreo::motion;

// The rotation-matrix FK the project started from, as the baseline.
void MatrixFkPose(const Eigen::Vector3d& root, const Eigen::Quaterniond* rotations, double* out) {
  const auto& parents = JointParents();
  const auto& offsets = RestOffsets();
  Eigen::Matrix3d global[kJointCount];
  Eigen::Vector3d position[kJointCount];
  global[0] = rotations[0].toRotationMatrix();
  position[0] = root;
  for (int j = 1; j < kJointCount; ++j) {
    const int p = parents[j];
    global[j] = global[p] * rotations[j].toRotationMatrix();
    position[j] = position[p] + global[p] * offsets[j];
  }
  for (int j = 0; j < kJointCount; ++j) {
    for (int k = 0; k < 3; ++k) out[3 * j + k] = position[j][k];
  }
}

// A dance-like random motion: joints turn smoothly between random keys, the root wanders.
Motion RandomMotion(int frames, std::uint64_t seed) {
  util::Random rng(seed);
  Motion m;
  m.Resize(frames);
  const auto random_rotation = [&] {
    Eigen::Vector3d axis(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    return Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0, 1.5), axis.normalized()));
  };
  for (int j = 0; j < kJointCount; ++j) {
    Eigen::Quaterniond from = random_rotation(), to = random_rotation();
    for (int f = 0; f < frames; ++f) {
      if (f % 20 == 0 && f > 0) from = to, to = random_rotation();
      m.Rotation(f, j) = from.slerp((f % 20) / 20.0, to);
    }
  }
  for (int f = 0; f < frames; ++f) {
    m.root_positions[f] = Eigen::Vector3d(std::sin(f * 1e-3), 0.9, std::cos(f * 1.3e-3));
  }
  return m;
}

struct Timing {
  double wall = 0;  // seconds
  double cpu = 0;   // CPU seconds of the whole process (all threads)
};

Timing Measure(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu = choreo::util::ProcessCpuSeconds();
  work();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
          choreo::util::ProcessCpuSeconds() - cpu};
}

// Medians of `runs` runs (after one warm-up run), at `threads` (0 = all).
Timing Time(int runs, int threads, const std::function<void()>& work) {
  ThreadLimit limit(threads);
  work();
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const Timing t = Measure(work);
    wall.push_back(t.wall), cpu.push_back(t.cpu);
  }
  return {Median(wall), Median(cpu)};
}

// One table row. The rate per core is items per CPU second, which a machine shared with other
// work does not distort the way wall time is; the ratio compares it with the baseline's.
void Row(const std::string& what, const std::string& size, int threads, const Timing& t,
         double items, const char* unit, double baseline_per_core) {
  const double per_core = items / t.cpu;
  std::printf("%-44s %8s %3s %9.4f %9.4f %11.3e %11.3e %-8s %8.2fx\n", what.c_str(), size.c_str(),
              threads == 0 ? "all" : std::to_string(threads).c_str(), t.wall, t.cpu, items / t.wall,
              per_core, unit, per_core / baseline_per_core);
}

// ---- the time-warp (Sec. III-F): beat segments of a 5-minute dance resampled as generation
// resamples them, 30 source frames played over 27 (stretch 0.9, every frame interpolated).
// Baseline: SamplePose one frame at a time, which computes every tangent and Hermite term per
// sample. Returns the largest |difference| between the two (0: bit for bit).
double TimeWarpRows(int runs, bool quick) {
  const int source_frames = quick ? 3600 : 18000, segment = 30, played = 27;
  const Motion dance = RandomMotion(source_frames, 4);
  const int segments = (source_frames - 1) / segment;
  const double out_frames = double(segments) * played;
  const std::string size = std::to_string(int(out_frames)) + "f";
  Motion by_sample;
  by_sample.Resize(segments * played);
  const Timing base = Time(runs, 1, [&] {
    for (int s = 0; s < segments; ++s) {
      for (int k = 0; k < played; ++k) {
        const double time = s * segment + double(k * (segment - 1)) / (played - 1);
        const int f = s * played + k;
        SamplePose(dance, time, &by_sample.root_positions[f], &by_sample.Rotation(f, 0));
      }
    }
  });
  const double per_core = out_frames / base.cpu;
  Row("time-warp baseline: SamplePose per frame", size, 1, base, out_frames, "frames/s", per_core);
  std::vector<Motion> warped(static_cast<std::size_t>(segments));
  Row("time-warp: ResampleSegment per beat", size, 1,
      Time(runs, 1,
           [&] {
             for (int s = 0; s < segments; ++s) {
               warped[std::size_t(s)] = ResampleSegment(dance, s * segment, segment, played);
             }
           }),
      out_frames, "frames/s", per_core);
  double worst = 0.0;
  for (int s = 0; s < segments; ++s) {
    for (int k = 0; k < played; ++k) {
      const int f = s * played + k;
      const Motion& w = warped[std::size_t(s)];
      worst = std::max(worst,
                       (w.root_positions[k] - by_sample.root_positions[f]).cwiseAbs().maxCoeff());
      for (int j = 0; j < kJointCount; ++j) {
        worst = std::max(
            worst,
            (w.Rotation(k, j).coeffs() - by_sample.Rotation(f, j).coeffs()).cwiseAbs().maxCoeff());
      }
    }
  }
  return worst;
}

// ---- forward kinematics: an hour of 60 fps motion. Returns the largest |difference| between
// the quaternion chain and the rotation-matrix baseline (m).
double ForwardKinematicsRows(int runs, bool quick) {
  const int frames = quick ? 21600 : 216000;
  const Motion motion = RandomMotion(frames, 1);
  JointPositions joints;
  std::vector<double> scalar_out(std::size_t(frames) * kJointCount * 3);
  const Timing scalar = Time(runs, 1, [&] {
    for (int f = 0; f < frames; ++f) {
      MatrixFkPose(motion.root_positions[f], &motion.local_rotations[std::size_t(f) * kJointCount],
                   &scalar_out[std::size_t(f) * kJointCount * 3]);
    }
  });
  const double base = frames / scalar.cpu;
  const std::string size = std::to_string(frames) + "f";
  Row("FK baseline: rotation matrices per pose", size, 1, scalar, frames, "frames/s", base);
  for (int threads : {1, 0}) {
    Row("FK quaternion chain, into a reused buffer", size, threads,
        Time(runs, threads, [&] { ForwardKinematics(motion, &joints); }), frames, "frames/s", base);
  }
  for (int threads : {1, 0}) {
    Row("FK quaternion chain, new result each call", size, threads,
        Time(runs, threads, [&] { joints = ForwardKinematics(motion); }), frames, "frames/s", base);
  }
  double worst = 0;
  for (std::size_t i = 0; i < scalar_out.size(); ++i) {
    worst = std::max(worst, std::abs(scalar_out[i] - joints.xyz[i]));
  }
  return worst;
}

// ---- D_pose: all pairs of C poses. Returns the baseline's checksum (so it is not optimised away).
double PoseDistanceRows(int runs, bool quick) {
  const JointPositions dance = ForwardKinematics(RandomMotion(5000, 2));
  std::vector<int> picks(5000);
  for (int i = 0; i < 5000; ++i) picks[i] = i;
  const std::vector<float> all_poses = PosesForDistance(dance, picks);
  // Baseline: the exact double-precision single-pair function over 500 x 500 pairs.
  std::vector<double> poses_d(all_poses.begin(), all_poses.end());
  double sink = 0;
  const int c_base = 500;
  const Timing single = Time(std::max(1, runs / 2), 1, [&] {
    for (int i = 0; i < c_base; ++i) {
      for (int j = 0; j < c_base; ++j) {
        sink += PoseDistance(&poses_d[std::size_t(i) * kPoseFloats],
                             &poses_d[std::size_t(j) * kPoseFloats]);
      }
    }
  });
  const double pair_base = double(c_base) * c_base / single.cpu;
  Row("D_pose baseline: AlignPoses per pair (double)", "500^2", 1, single, double(c_base) * c_base,
      "pairs/s", pair_base);
  std::vector<int> sizes = {500, 1000, 2000, 5000};
  if (quick) sizes = {500, 1000};
  for (int c : sizes) {
    const std::vector<float> poses(all_poses.begin(),
                                   all_poses.begin() + std::size_t(c) * kPoseFloats);
    std::vector<float> out(std::size_t(c) * c);
    const double pairs = double(c) * c;
    const std::string label = std::to_string(c) + "^2";
    for (PoseKernel kernel : {PoseKernel::kGeneric, PoseKernel::kAuto}) {
      if (kernel == PoseKernel::kGeneric && c != 2000 && !quick) continue;
      const PoseDistanceJob job{poses, poses, out, kernel};
      const std::string name = std::string("PoseDistanceJob all pairs, ") + PoseKernelName(kernel);
      for (int threads : {1, 0}) {
        Row(name, label, threads, Time(runs, threads, [&] { job.Run(); }), pairs, "pairs/s",
            pair_base);
      }
    }
  }
  return sink;
}

// ---- motion writers: a 5-minute dance at 60 fps, one thread. Prints the files' sizes.
void WriterRows(int runs) {
  const int dance_frames = 18000;
  const Motion five_minutes = RandomMotion(dance_frames, 3);
  const std::string dance_size = std::to_string(dance_frames) + "f";
  std::size_t bvh_bytes = 0, glb_bytes = 0, gltf_bytes = 0;
  const Timing bvh = Time(runs, 1, [&] { bvh_bytes = storage::SerializeBvh(five_minutes).size(); });
  const double writer_base = dance_frames / bvh.cpu;
  Row("writer baseline: BVH text in memory", dance_size, 1, bvh, dance_frames, "frames/s",
      writer_base);
  Row("glTF .glb in memory", dance_size, 1,
      Time(runs, 1, [&] { glb_bytes = storage::SerializeGlb(five_minutes).size(); }), dance_frames,
      "frames/s", writer_base);
  Row("glTF .gltf (base64 buffer) in memory", dance_size, 1,
      Time(runs, 1, [&] { gltf_bytes = storage::SerializeGltf(five_minutes).size(); }),
      dance_frames, "frames/s", writer_base);
  const std::string glb_path =
      (std::filesystem::temp_directory_path() / "bench_motion_writer.glb").string();
  Row("glTF .glb to a file (WriteMotion)", dance_size, 1,
      Time(runs, 1, [&] { storage::WriteMotion(glb_path, five_minutes); }), dance_frames,
      "frames/s", writer_base);
  std::remove(glb_path.c_str());
  std::printf("5-minute dance files: .glb %.2f MB (target < 8 MB), .gltf %.2f MB, .bvh %.2f MB\n",
              glb_bytes / 1e6, gltf_bytes / 1e6, bvh_bytes / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 7;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else {
      const bool help = !std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h");
      if (!help) std::fprintf(stderr, "bench_motion: unknown or incomplete option %s\n", argv[i]);
      std::fputs("usage: bench_motion [--runs N] [--quick]\n", help ? stdout : stderr);
      return help ? 0 : 2;
    }
  }
  std::printf("bench_motion: %d hardware threads, %d runs per row (median), D_pose kernel: %s\n",
              HardwareThreads(), runs, PoseKernelName(PoseKernel::kAuto));
  std::printf("%-44s %8s %3s %9s %9s %11s %11s %-8s %9s\n", "what", "size", "thr", "wall s",
              "cpu s", "rate/wall", "rate/core", "unit", "vs base");
  const double fk_worst = ForwardKinematicsRows(runs, quick);
  const double sink = PoseDistanceRows(runs, quick);
  const double warp_bits = TimeWarpRows(runs, quick);
  WriterRows(runs);
  std::printf("FK quaternion chain vs rotation matrices: max |difference| %.3g m; checksum %.6g\n",
              fk_worst, sink);
  std::printf("time-warp, cached splines vs one sample at a time: %s\n",
              warp_bits == 0.0 ? "bit for bit the same" : "DIFFERENT");
  return 0;
}
