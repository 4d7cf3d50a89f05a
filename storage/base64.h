// Base64 (RFC 4648, standard alphabet, padded): how the HTML preview carries binary data (motion,
// audio) inside one self-contained file, and how tests read PNG screenshots back.
#pragma once

#include <string>
#include <string_view>

namespace choreo::storage {

std::string Base64Encode(std::string_view bytes);
// Appends the encoding of `bytes` to `out` (no copy of the encoded text: glTF buffers are MBs).
void AppendBase64(std::string_view bytes, std::string* out);
// Ignores ASCII whitespace; throws Error(kFormat) on any other character outside the alphabet or
// on bad padding.
std::string Base64Decode(std::string_view text);

}  // namespace choreo::storage
