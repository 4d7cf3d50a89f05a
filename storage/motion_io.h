// Reading and writing motion files by extension: .pkl (AIST++ SMPL pickle), .npz (the same keys),
// .bvh (SMPL skeleton, Y up), .h5 (choreo's motion HDF5 file, with FK joint positions); written
// only: .gltf / .glb (glTF 2.0 with a skinned body, for engines and viewers; storage/gltf.h).
// Contract shared by convert/info/generate/eval/preview; implemented in storage/motion_*.cpp.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/motion/motion.h"

namespace choreo::storage {

struct MotionReadOptions {
  double fps = 0.0;  // frame rate to assume where the file does not say (pkl, npz); 0 = 60
};

struct MotionWriteOptions {
  // Provenance attributes stored where the format has room for them (HDF5 attributes, glTF
  // asset extras).
  std::map<std::string, std::string> attributes;
  // Compress where the format can (.h5: gzip); off, files are written in a few ms.
  bool compress = false;
  // The provenance JSON text of the output, embedded where the format has room for a document
  // (glTF animation extras); empty: none.
  std::string provenance_json;
};

// Throws Error naming the file: kNotFound, kFormat (malformed, unsupported extension), or
// kInvalidInput (wrong skeleton, NaN).
motion::Motion ReadMotion(const std::string& path, const MotionReadOptions& options = {});
// Writes atomically; the format follows the extension.
void WriteMotion(const std::string& path, const motion::Motion& motion,
                 const MotionWriteOptions& options = {});

// True if `path` has an extension ReadMotion understands.
bool IsMotionFile(const std::string& path);
// The extensions WriteMotion writes (lower case, no dot: bvh, pkl, npz, h5, gltf, glb), and
// whether `path` has one of them.
const std::vector<std::string>& MotionOutputExtensions();
bool IsMotionOutputFile(const std::string& path);

// A motion file as read, before ReadMotion's checks, with what the format says beyond the
// Motion: for `choreo info`, which reports problems instead of refusing the file.
struct MotionFileDetails {
  std::string format;          // "AIST++ SMPL pickle", "SMPL NPZ", "BVH", "choreo motion HDF5"
  motion::Motion motion;       // not validated; quaternions as stored
  bool fps_from_file = false;  // false: the frame rate was assumed (options.fps, or 60)
  // Bone length of each joint (index 0 unused) implied by the file: BVH offsets (in metres after
  // the unit scale), or the mean over frames of the stored FK joints (.h5). Empty if the format
  // has no skeleton (pkl, npz).
  std::vector<double> bone_lengths;
  std::vector<std::string> notes;                 // e.g. "no smpl_scaling: smpl_trans is metres"
  std::map<std::string, std::string> attributes;  // provenance (.h5)
};
MotionFileDetails InspectMotionFile(const std::string& path, const MotionReadOptions& options = {});

}  // namespace choreo::storage
