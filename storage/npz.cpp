#include "storage/npz.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <limits>

#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

constexpr std::uint32_t kLocalHeader = 0x04034b50;
constexpr std::uint32_t kCentralHeader = 0x02014b50;
constexpr std::uint32_t kEndOfDirectory = 0x06054b50;
constexpr std::uint32_t kZip64End = 0x06064b50;
constexpr std::uint32_t kZip64Locator = 0x07064b50;
// Deflate cannot expand data by more than ~1032:1; a larger claim is corrupt or hostile.
constexpr std::uint64_t kMaxDeflateRatio = 1032;
constexpr std::uint64_t kMaxMemberBytes = 0xffffffffu;  // zlib counts in 32 bits
constexpr std::uint64_t kMaxNpzBytes = std::uint64_t{8} << 30;

// Bounds-checked little-endian reads at absolute offsets of the archive.
class Bytes {
 public:
  Bytes(std::string_view data, const std::string& name) : data_(data), name_(name) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(ErrorKind::kFormat, name_ + ": not a readable NPZ (zip) archive: " + what);
  }
  std::string_view Slice(std::uint64_t offset, std::uint64_t size, const char* what) const {
    if (offset > data_.size() || size > data_.size() - offset) {
      Fail(std::string(what) + " at byte " + std::to_string(offset) + " (" + std::to_string(size) +
           " bytes) runs past the end of the file (" + std::to_string(data_.size()) + " bytes)");
    }
    return data_.substr(offset, size);
  }
  std::uint64_t Unsigned(std::uint64_t offset, int size) const {
    const std::string_view b = Slice(offset, size, "a record");
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= std::uint64_t{static_cast<unsigned char>(b[i])} << (8 * i);
    return v;
  }
  std::size_t size() const { return data_.size(); }
  const std::string& name() const { return name_; }

 private:
  std::string_view data_;
  const std::string& name_;
};

struct Member {
  std::string file_name;
  int method = 0;
  std::uint32_t crc = 0;
  std::uint64_t compressed = 0;
  std::uint64_t uncompressed = 0;
  std::uint64_t local_offset = 0;
};

// Applies a zip64 extended-information extra field (id 1) to the fields that overflowed.
void ApplyZip64(const Bytes& z, std::uint64_t extra, std::uint64_t extra_size, Member* m,
                bool uncompressed_overflow, bool compressed_overflow, bool offset_overflow) {
  std::uint64_t pos = extra;
  const std::uint64_t end = extra + extra_size;
  while (pos + 4 <= end) {
    const auto id = z.Unsigned(pos, 2), size = z.Unsigned(pos + 2, 2);
    if (pos + 4 + size > end) z.Fail("extra field longer than its record");
    if (id == 1) {
      std::uint64_t field = pos + 4;
      const auto take = [&](std::uint64_t* value) {
        if (field + 8 > pos + 4 + size) z.Fail("zip64 field too short");
        *value = z.Unsigned(field, 8);
        field += 8;
      };
      if (uncompressed_overflow) take(&m->uncompressed);
      if (compressed_overflow) take(&m->compressed);
      if (offset_overflow) take(&m->local_offset);
      return;
    }
    pos += 4 + size;
  }
  if (uncompressed_overflow || compressed_overflow || offset_overflow) {
    z.Fail("member '" + m->file_name + "' lacks its zip64 sizes");
  }
}

std::vector<Member> CentralDirectory(const Bytes& z) {
  // The end-of-directory record is in the last 22 + 65535 bytes (a comment may follow it).
  if (z.size() < 22) z.Fail("too short (" + std::to_string(z.size()) + " bytes)");
  std::uint64_t eocd = z.size() - 22;
  const std::uint64_t lowest = z.size() > 22 + 65535 ? z.size() - 22 - 65535 : 0;
  while (z.Unsigned(eocd, 4) != kEndOfDirectory) {
    if (eocd == lowest) z.Fail("no end-of-central-directory record (not a zip file?)");
    --eocd;
  }
  std::uint64_t entries = z.Unsigned(eocd + 10, 2);
  std::uint64_t directory_size = z.Unsigned(eocd + 12, 4);
  std::uint64_t directory_offset = z.Unsigned(eocd + 16, 4);
  if (eocd >= 20 && z.Unsigned(eocd - 20, 4) == kZip64Locator) {
    const std::uint64_t record = z.Unsigned(eocd - 20 + 8, 8);
    if (z.Unsigned(record, 4) != kZip64End) z.Fail("bad zip64 end-of-directory record");
    entries = z.Unsigned(record + 32, 8);
    directory_size = z.Unsigned(record + 40, 8);
    directory_offset = z.Unsigned(record + 48, 8);
  }
  z.Slice(directory_offset, directory_size, "the central directory");
  // Each entry takes at least 46 bytes, which bounds the count by the bytes present.
  if (entries > directory_size / 46) z.Fail("central directory claims too many members");
  std::vector<Member> members;
  std::uint64_t pos = directory_offset;
  for (std::uint64_t i = 0; i < entries; ++i) {
    if (z.Unsigned(pos, 4) != kCentralHeader) z.Fail("corrupt central directory entry");
    Member m;
    const auto flags = z.Unsigned(pos + 8, 2);
    m.method = static_cast<int>(z.Unsigned(pos + 10, 2));
    m.crc = static_cast<std::uint32_t>(z.Unsigned(pos + 16, 4));
    m.compressed = z.Unsigned(pos + 20, 4);
    m.uncompressed = z.Unsigned(pos + 24, 4);
    const auto name_size = z.Unsigned(pos + 28, 2), extra_size = z.Unsigned(pos + 30, 2);
    const auto comment_size = z.Unsigned(pos + 32, 2);
    m.local_offset = z.Unsigned(pos + 42, 4);
    m.file_name = std::string(z.Slice(pos + 46, name_size, "a member name"));
    z.Slice(pos + 46 + name_size, extra_size + comment_size, "a member's extra fields");
    ApplyZip64(z, pos + 46 + name_size, extra_size, &m, m.uncompressed == 0xffffffffu,
               m.compressed == 0xffffffffu, m.local_offset == 0xffffffffu);
    if (flags & 1) z.Fail("member '" + m.file_name + "' is encrypted");
    members.push_back(std::move(m));
    pos += 46 + name_size + extra_size + comment_size;
  }
  return members;
}

std::string Inflate(const Bytes& z, std::string_view compressed, const Member& m) {
  if (m.uncompressed > kMaxMemberBytes ||
      m.uncompressed > kMaxDeflateRatio * std::max<std::uint64_t>(m.compressed, 1)) {
    z.Fail("member '" + m.file_name + "' claims " + std::to_string(m.uncompressed) +
           " bytes from " + std::to_string(m.compressed) + " compressed bytes");
  }
  std::string out(m.uncompressed, '\0');
  z_stream stream{};
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) z.Fail("zlib cannot start");
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  stream.avail_in = static_cast<uInt>(compressed.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int status = inflate(&stream, Z_FINISH);
  const std::uint64_t produced = stream.total_out;
  inflateEnd(&stream);
  if (status != Z_STREAM_END || produced != m.uncompressed) {
    z.Fail("member '" + m.file_name + "' does not inflate to its declared " +
           std::to_string(m.uncompressed) + " bytes (corrupt data)");
  }
  return out;
}

std::string MemberData(const Bytes& z, const Member& m) {
  if (z.Unsigned(m.local_offset, 4) != kLocalHeader) {
    z.Fail("member '" + m.file_name + "' has no local header");
  }
  const std::uint64_t data =
      m.local_offset + 30 + z.Unsigned(m.local_offset + 26, 2) + z.Unsigned(m.local_offset + 28, 2);
  const std::string_view raw = z.Slice(data, m.compressed, "member data");
  if (m.compressed > kMaxMemberBytes) z.Fail("member '" + m.file_name + "' is larger than 4 GB");
  std::string out;
  if (m.method == 0) {
    if (m.compressed != m.uncompressed) z.Fail("stored member '" + m.file_name + "' sizes differ");
    out = std::string(raw);
  } else if (m.method == 8) {
    out = Inflate(z, raw, m);
  } else {
    z.Fail("member '" + m.file_name + "' uses compression method " + std::to_string(m.method) +
           " (stored and deflate are supported)");
  }
  // zlib's crc32 takes a uInt length: feed it in pieces.
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t at = 0; at < out.size(); at += 1u << 30) {
    const std::size_t piece = std::min<std::size_t>(out.size() - at, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(out.data() + at), static_cast<uInt>(piece));
  }
  if (crc != m.crc) z.Fail("member '" + m.file_name + "' fails its CRC-32 check (corrupt data)");
  return out;
}

// ---- .npy ----

// The header is a Python dict literal: {'descr': '<f4', 'fortran_order': False, 'shape': (3, 72), }
class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::string what) : text_(text), what_(std::move(what)) {}

  struct Header {
    std::string descr;
    bool fortran = false;
    std::vector<std::int64_t> shape;
    bool has_descr = false, has_order = false, has_shape = false;
    bool structured = false;  // descr was a list (a record dtype)
  };

  Header Parse() {
    Header h;
    Expect('{');
    while (!Accept('}')) {
      const std::string key = String();
      Expect(':');
      if (key == "descr") {
        h.has_descr = true;
        if (Peek() == '[') {
          h.structured = true;
          SkipBalanced();
        } else {
          h.descr = String();
        }
      } else if (key == "fortran_order") {
        h.has_order = true;
        h.fortran = Bool();
      } else if (key == "shape") {
        h.has_shape = true;
        h.shape = Tuple();
      } else {
        Fail("unknown header key '" + key + "'");
      }
      if (!Accept(',')) {
        Expect('}');
        break;
      }
    }
    if (!h.has_descr || !h.has_order || !h.has_shape)
      Fail("header lacks descr, fortran_order or shape");
    return h;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(ErrorKind::kFormat, what_ + ": malformed .npy header: " + what);
  }
  void Skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  char Peek() {
    Skip();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  bool Accept(char c) {
    if (Peek() != c) return false;
    ++pos_;
    return true;
  }
  void Expect(char c) {
    if (!Accept(c)) Fail(std::string("expected '") + c + "'");
  }
  std::string String() {
    const char quote = Peek();
    if (quote != '\'' && quote != '"') Fail("expected a string");
    const std::size_t end = text_.find(quote, ++pos_);
    if (end == std::string_view::npos) Fail("unterminated string");
    std::string s(text_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return s;
  }
  bool Bool() {
    Skip();
    for (const auto& [word, value] :
         {std::pair<const char*, bool>{"True", true}, {"False", false}}) {
      const std::string_view w(word);
      if (text_.substr(pos_, w.size()) == w) {
        pos_ += w.size();
        return value;
      }
    }
    Fail("expected True or False");
  }
  std::vector<std::int64_t> Tuple() {
    Expect('(');
    std::vector<std::int64_t> values;
    while (!Accept(')')) {
      Skip();
      std::int64_t v = 0;
      const std::size_t start = pos_;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        if (v > (std::numeric_limits<std::int64_t>::max() - 9) / 10) Fail("dimension too large");
        v = v * 10 + (text_[pos_++] - '0');
      }
      if (pos_ == start) Fail("expected a dimension");
      if (pos_ < text_.size() && text_[pos_] == 'L') ++pos_;  // Python 2 long
      if (values.size() >= 32) Fail("more than 32 dimensions");
      values.push_back(v);
      if (!Accept(',')) {
        Expect(')');
        break;
      }
    }
    return values;
  }
  void SkipBalanced() {
    int depth = 0;
    do {
      if (pos_ >= text_.size()) Fail("unbalanced brackets");
      const char c = text_[pos_++];
      if (c == '[' || c == '(') ++depth;
      if (c == ']' || c == ')') --depth;
    } while (depth > 0);
  }

  std::string_view text_;
  std::string what_;
  std::size_t pos_ = 0;
};

// Decodes one .npy file into `dict` under `key` (or lists it as non-numeric).
void ParseNpy(std::string_view npy, const std::string& key, const std::string& what,
              NumpyDict* dict) {
  const auto fail = [&](const std::string& why) {
    throw Error(ErrorKind::kFormat, what + ": not a .npy array: " + why);
  };
  if (npy.size() < 10 || npy.substr(0, 6) != std::string_view("\x93NUMPY", 6)) fail("bad magic");
  const int major = static_cast<unsigned char>(npy[6]);
  if (major < 1 || major > 3) fail("unsupported version " + std::to_string(major));
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  if (npy.size() < 8 + length_bytes) fail("truncated header");
  std::uint64_t header_size = 0;
  for (std::size_t i = 0; i < length_bytes; ++i) {
    header_size |= std::uint64_t{static_cast<unsigned char>(npy[8 + i])} << (8 * i);
  }
  const std::size_t data_start = 8 + length_bytes;
  if (header_size > npy.size() - data_start) fail("header runs past the end");
  const auto header = HeaderParser(npy.substr(data_start, header_size), what).Parse();
  const auto dtype = header.structured ? std::nullopt : ParseNumpyDtype(header.descr);
  if (!dtype) {
    dict->other_keys.push_back(key);  // strings, objects, records: not motion data
    return;
  }
  dict->arrays[key] = DecodeNumpyArray(*dtype, header.shape, header.fortran,
                                       npy.substr(data_start + header_size), what);
}

std::string NpyBytes(const NumpyArray& array) {
  const int size = array.dtype.item_size;
  Require(array.dtype.kind == 'f' && (size == 4 || size == 8), ErrorKind::kInternal,
          "NPZ writer: only float32 and float64 arrays");
  std::string shape;
  for (std::size_t i = 0; i < array.shape.size(); ++i) {
    shape += (i ? ", " : "") + std::to_string(array.shape[i]);
  }
  if (array.shape.size() == 1) shape += ",";
  std::string header = std::string("{'descr': '<f") + char('0' + size) +
                       "', 'fortran_order': False, 'shape': (" + shape + "), }";
  // numpy pads the header with spaces and a newline so the data starts on a 64-byte boundary.
  const std::size_t unpadded = 10 + header.size() + 1;
  header += std::string((64 - unpadded % 64) % 64, ' ') + "\n";
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + EncodeFloats(array.values, size);
}

void PutLe(std::string* out, std::uint64_t v, int size) {
  for (int i = 0; i < size; ++i) *out += static_cast<char>(v >> (8 * i));
}

}  // namespace

NumpyDict ParseNpz(std::string_view bytes, const std::string& name_for_errors) {
  const Bytes z(bytes, name_for_errors);
  NumpyDict dict;
  for (const Member& m : CentralDirectory(z)) {
    const std::string& file = m.file_name;
    if (file.size() < 4 || file.compare(file.size() - 4, 4, ".npy") != 0) {
      dict.other_keys.push_back(file);
      continue;
    }
    const std::string key = file.substr(0, file.size() - 4);
    ParseNpy(MemberData(z, m), key, name_for_errors + ": " + file, &dict);
  }
  return dict;
}

NumpyDict ReadNpz(const std::string& path) {
  return ParseNpz(ReadFile(path, kMaxNpzBytes), path);
}

std::string SerializeNpz(const NpzMembers& members) {
  std::string out, directory;
  for (const auto& [key, array] : members) {
    const std::string name = key + ".npy";
    const std::string data = NpyBytes(array);
    Require(data.size() < 0xffffffffu && out.size() < 0xffffffffu, ErrorKind::kInvalidInput,
            "NPZ writer: member '" + name + "' is larger than 4 GB");
    const auto crc =
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size()));
    const std::uint64_t offset = out.size();
    // Version 2.0, no flags, stored, time 00:00 date 1980-01-01 (what numpy writes).
    const auto common = [&](std::string* record) {
      PutLe(record, 20, 2), PutLe(record, 0, 2), PutLe(record, 0, 2), PutLe(record, 0, 2),
          PutLe(record, 0x21, 2), PutLe(record, crc, 4), PutLe(record, data.size(), 4),
          PutLe(record, data.size(), 4), PutLe(record, name.size(), 2), PutLe(record, 0, 2);
    };
    PutLe(&out, kLocalHeader, 4);
    common(&out);
    out += name + data;
    PutLe(&directory, kCentralHeader, 4);
    PutLe(&directory, 20, 2);  // made by
    common(&directory);
    PutLe(&directory, 0, 2), PutLe(&directory, 0, 2), PutLe(&directory, 0, 2);
    PutLe(&directory, 0, 4), PutLe(&directory, offset, 4);
    directory += name;
  }
  const std::uint64_t directory_offset = out.size();
  out += directory;
  PutLe(&out, kEndOfDirectory, 4);
  PutLe(&out, 0, 2), PutLe(&out, 0, 2);
  PutLe(&out, members.size(), 2), PutLe(&out, members.size(), 2);
  PutLe(&out, directory.size(), 4), PutLe(&out, directory_offset, 4), PutLe(&out, 0, 2);
  return out;
}

void WriteNpz(const std::string& path, const NpzMembers& members) {
  WriteFileAtomically(path, SerializeNpz(members));
}

SmplPickle ReadSmplNpz(const std::string& path) {
  return SmplFromNumpy(ReadNpz(path), path);
}

void WriteSmplNpz(const std::string& path, const SmplPickle& smpl, double fps) {
  const NumpyDtype f32{'f', 4, false}, f64{'f', 8, false};
  NpzMembers members;
  members.push_back({"smpl_poses", NumpyArray{f32, {smpl.frames, 72}, smpl.poses}});
  members.push_back({"smpl_trans", NumpyArray{f32, {smpl.frames, 3}, smpl.trans}});
  members.push_back({"smpl_scaling", NumpyArray{f32, {1}, {smpl.scaling.value_or(1.0)}}});
  members.push_back({"smpl_loss", NumpyArray{f64, {}, {smpl.loss.value_or(0.0)}}});
  members.push_back({"fps", NumpyArray{f64, {}, {fps}}});
  WriteNpz(path, members);
}

}  // namespace choreo::storage
