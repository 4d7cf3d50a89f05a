// NPZ archives (numpy.savez / savez_compressed): a zip file of .npy members, one per key.
// The zip container is libzip's, read from memory: stored and deflated members, zip64 records and
// data descriptors, each member's CRC-32 checked, every local header checked against the central
// directory. The reader adds .npy versions 1-3, bounds every declared size by the bytes present
// (before allocating), and reports anything else (encryption, other compression methods,
// malformed headers) as Error(kFormat) naming the file. Members that are not numeric arrays
// (strings, objects) are listed, not decoded.
// The writer writes what numpy.savez writes: stored members, .npy version 1.0, little-endian,
// C order, with a fixed timestamp so the same arrays give the same bytes.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/motion/motion.h"
#include "storage/numpy_array.h"
#include "storage/smpl_pickle.h"

namespace choreo::storage {

NumpyDict ReadNpz(const std::string& path);
NumpyDict ParseNpz(std::string_view bytes, const std::string& name_for_errors);

// Arrays are written with their dtype (float32 and float64 are supported), in the given order.
using NpzMembers = std::vector<std::pair<std::string, NumpyArray>>;
std::string SerializeNpz(const NpzMembers& members);
void WriteNpz(const std::string& path, const NpzMembers& members);

// SMPL motion as NPZ: the AIST++ pickle's keys (smpl_poses (N,72), smpl_trans (N,3),
// smpl_scaling (1,) as float32, smpl_loss as a float64 number) plus "fps" (float64 number).
SmplPickle ReadSmplNpz(const std::string& path);
void WriteSmplNpz(const std::string& path, const SmplPickle& smpl, double fps);

}  // namespace choreo::storage
