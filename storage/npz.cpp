#include "storage/npz.h"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <memory>

#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::storage {
namespace {

// Deflate cannot expand data by more than ~1032:1; a larger claim is corrupt or hostile. libzip
// trusts a member's declared size, and the reader allocates it before inflating: these bound it.
constexpr std::uint64_t kMaxDeflateRatio = 1032;
constexpr std::uint64_t kMaxMemberBytes = 0xffffffffu;  // far beyond any motion
constexpr std::uint64_t kMaxNpzBytes = std::uint64_t{8} << 30;

[[noreturn]] void FailArchive(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::kFormat, name + ": not a readable NPZ (zip) archive: " + what);
}

struct ArchiveDiscard {
  void operator()(zip_t* archive) const { zip_discard(archive); }
};
struct FileClose {
  void operator()(zip_file_t* file) const { zip_fclose(file); }
};
struct SourceFree {
  void operator()(zip_source_t* source) const { zip_source_free(source); }
};
using Archive = std::unique_ptr<zip_t, ArchiveDiscard>;
using MemberFile = std::unique_ptr<zip_file_t, FileClose>;
using Source = std::unique_ptr<zip_source_t, SourceFree>;

// libzip's message for `error`, which it then releases.
std::string TakeMessage(zip_error_t* error) {
  std::string message = zip_error_strerror(error);
  zip_error_fini(error);
  return message;
}

// Why libzip refused to open an archive, in words about the file where its own are terse (its
// NOENT, "No such file", means a missing extra field: at open, a zip64 one).
const char* OpenReason(int code) {
  switch (code) {
    case ZIP_ER_NOZIP:
      return "no valid end-of-central-directory record (not a zip file, or truncated)";
    case ZIP_ER_INCONS:
      return "its records contradict each other or run past the end of the file (corrupt data)";
    case ZIP_ER_NOENT: return "a member's sizes or offset point to a zip64 record it lacks";
    default: return nullptr;
  }
}

std::string OpenFailure(zip_error_t* error) {
  const char* reason = OpenReason(zip_error_code_zip(error));
  const std::string libzip = TakeMessage(error);
  return reason ? std::string(reason) + " (libzip: " + libzip + ")" : libzip;
}

// The archive over `bytes`, which must outlive it. ZIP_CHECKCONS: every local header must agree
// with its central directory entry (numpy's and choreo's archives do).
Archive OpenArchive(std::string_view bytes, const std::string& name) {
  // libzip opens an empty file as an empty archive; numpy refuses it, and so does choreo.
  if (bytes.empty()) FailArchive(name, "the file is empty");
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &error);
  zip_t* archive =
      source ? zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error) : nullptr;
  if (!archive) {
    zip_source_free(source);  // not taken by a failed open; null is ignored
    FailArchive(name, OpenFailure(&error));
  }
  zip_error_fini(&error);
  return Archive(archive);
}

// What the reader takes: what numpy writes (stored or deflated, unencrypted), of a size the
// archive can hold.
void CheckMember(const zip_stat_t& st, std::size_t archive_bytes, const std::string& name) {
  const std::string member = std::string("member '") + st.name + "'";
  if (st.encryption_method != ZIP_EM_NONE) FailArchive(name, member + " is encrypted");
  if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE) {
    FailArchive(name, member + " uses compression method " + std::to_string(st.comp_method) +
                          " (stored and deflate are supported)");
  }
  if (st.comp_size > archive_bytes || st.size > kMaxMemberBytes ||
      st.size > kMaxDeflateRatio * std::max<std::uint64_t>(st.comp_size, 1)) {
    FailArchive(name, member + " claims " + std::to_string(st.size) + " bytes from " +
                          std::to_string(st.comp_size) + " compressed bytes in a file of " +
                          std::to_string(archive_bytes));
  }
}

[[noreturn]] void FailRead(zip_file_t* file, const std::string& member, const std::string& name) {
  zip_error_t* error = zip_file_get_error(file);
  if (zip_error_code_zip(error) == ZIP_ER_CRC) {
    FailArchive(name, member + " fails its CRC-32 check (corrupt data)");
  }
  FailArchive(name, member + ": " + zip_error_strerror(error));
}

// The member's bytes, exactly its declared size; libzip inflates and checks the CRC-32.
std::string ReadMember(zip_t* archive, const zip_stat_t& st, const std::string& name) {
  const std::string member = std::string("member '") + st.name + "'";
  const MemberFile file(zip_fopen_index(archive, st.index, 0));
  if (!file) FailArchive(name, member + ": " + zip_strerror(archive));
  std::string out(st.size, '\0');
  for (std::uint64_t done = 0; done < out.size();) {
    const zip_int64_t n = zip_fread(file.get(), out.data() + done, out.size() - done);
    if (n < 0) FailRead(file.get(), member, name);
    if (n == 0) {
      FailArchive(name, member + " ends before its declared " + std::to_string(st.size) +
                            " bytes (corrupt data)");
    }
    done += static_cast<std::uint64_t>(n);
  }
  char more = 0;  // libzip checks the size and CRC-32 when a read reaches the end
  const zip_int64_t n = zip_fread(file.get(), &more, 1);
  if (n < 0) FailRead(file.get(), member, name);
  if (n > 0) {
    FailArchive(name, member + " holds more than its declared " + std::to_string(st.size) +
                          " bytes (corrupt data)");
  }
  return out;
}

// ---- .npy ----
// Hand-written: Debian has no C++ .npy library (Boost.Python's NumPy needs an interpreter), and the
// format is one dict-literal header before the raw array.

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

[[noreturn]] void FailWrite(const std::string& what) {
  throw Error(ErrorKind::kInternal, "NPZ writer: " + what);
}

// Adds `data` (which must live until zip_close) as a member the way numpy.savez writes one:
// stored, dated 1980-01-01 00:00. A DOS time, not zip_file_set_mtime, which converts through
// the local time zone: the bytes must not depend on when or where they are written.
void AddStoredMember(zip_t* archive, const std::string& name, const std::string& data) {
  zip_source_t* source = zip_source_buffer(archive, data.data(), data.size(), 0);
  const zip_int64_t index = source ? zip_file_add(archive, name.c_str(), source, 0) : -1;
  if (index < 0) {
    zip_source_free(source);  // not taken by a failed add; null is ignored
    FailWrite("member '" + name + "': " + zip_strerror(archive));
  }
  const auto at = static_cast<zip_uint64_t>(index);
  if (zip_set_file_compression(archive, at, ZIP_CM_STORE, 0) != 0 ||
      zip_file_set_dostime(archive, at, 0, 0x21, 0) != 0 ||
      zip_file_set_external_attributes(archive, at, 0, ZIP_OPSYS_UNIX, 0100644u << 16) != 0) {
    FailWrite("member '" + name + "': " + zip_strerror(archive));
  }
}

// The bytes libzip wrote into an in-memory buffer source.
std::string SourceBytes(zip_source_t* source) {
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_source_stat(source, &st) != 0 || zip_source_open(source) != 0) {
    FailWrite(zip_error_strerror(zip_source_error(source)));
  }
  std::string out(st.size, '\0');
  const zip_int64_t n = zip_source_read(source, out.data(), out.size());
  zip_source_close(source);
  if (n != static_cast<zip_int64_t>(out.size())) FailWrite("short read of the archive buffer");
  return out;
}

}  // namespace

NumpyDict ParseNpz(std::string_view bytes, const std::string& name_for_errors) {
  const Archive archive = OpenArchive(bytes, name_for_errors);
  NumpyDict dict;
  const zip_int64_t count = zip_get_num_entries(archive.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(archive.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0) {
      FailArchive(name_for_errors, zip_strerror(archive.get()));
    }
    const std::string file = st.name;
    if (file.size() < 4 || file.compare(file.size() - 4, 4, ".npy") != 0) {
      dict.other_keys.push_back(file);
      continue;
    }
    CheckMember(st, bytes.size(), name_for_errors);
    const std::string key = file.substr(0, file.size() - 4);
    ParseNpy(ReadMember(archive.get(), st, name_for_errors), key, name_for_errors + ": " + file,
             &dict);
  }
  return dict;
}

NumpyDict ReadNpz(const std::string& path) {
  return ParseNpz(ReadFile(path, kMaxNpzBytes), path);
}

std::string SerializeNpz(const NpzMembers& members) {
  std::vector<std::string> npy;  // the members' bytes, read by zip_close
  npy.reserve(members.size());
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* buffer = zip_source_buffer_create(nullptr, 0, 0, &error);
  zip_t* opened = buffer ? zip_open_from_source(buffer, ZIP_TRUNCATE, &error) : nullptr;
  if (!opened) {
    zip_source_free(buffer);
    FailWrite(TakeMessage(&error));
  }
  zip_error_fini(&error);
  zip_source_keep(buffer);  // the bytes are read from it after zip_close frees the archive
  const Source output(buffer);
  Archive archive(opened);
  for (const auto& [key, array] : members) {
    npy.push_back(NpyBytes(array));
    AddStoredMember(archive.get(), key + ".npy", npy.back());
  }
  if (zip_close(archive.get()) != 0) FailWrite(zip_strerror(archive.get()));
  archive.release();  // zip_close freed it
  return SourceBytes(output.get());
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
