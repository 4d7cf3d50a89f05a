#include "storage/hdf5_file.h"

#include <hdf5.h>

#include <filesystem>
#include <mutex>
#include <numeric>
#include <type_traits>

#include "core/error.h"

namespace choreo::storage {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 >= 1.10 uses 64-bit identifiers");

std::recursive_mutex& Hdf5Mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

// Once per process, before any other HDF5 call: no exit handler. After a write fails (a full
// disk), HDF5 cannot close the file, and its exit handler would crash closing it again; every
// file choreo opens is closed by H5File, so the handler has nothing else to do.
void DisableHdf5ExitHandler() {
  static std::once_flag once;
  std::call_once(once, [] { H5dont_atexit(); });
}

// HDF5 prints its error stack to stderr by default; choreo folds the library's reason into its
// own error instead (RequireHdf5). Debian's HDF5 keeps the setting per thread.
void SilenceHdf5Errors() {
  thread_local bool silenced = false;
  if (!silenced) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  silenced = true;
}

// Every call into HDF5 holds this: the process-wide lock, with the calling thread's error
// printing off.
class Hdf5Lock {
 public:
  Hdf5Lock() : lock_(Hdf5Mutex()) {
    DisableHdf5ExitHandler();
    SilenceHdf5Errors();
  }

 private:
  std::lock_guard<std::recursive_mutex> lock_;
};

herr_t CollectError(unsigned, const H5E_error2_t* error, void* errors) {
  if (error->desc != nullptr && error->desc[0] != '\0') {
    static_cast<std::vector<std::string>*>(errors)->push_back(error->desc);
  }
  return 0;
}

// The reason HDF5 gives for the failure just seen, then clears the thread's error stack: the
// system's words where a read or write failed ("No space left on device"), else the innermost
// error. Empty when HDF5 gave none.
std::string Hdf5Reason() {
  std::vector<std::string> errors;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, CollectError, &errors);
  H5Eclear2(H5E_DEFAULT);
  const std::string marker = "error message = '";
  for (const std::string& error : errors) {
    const std::size_t at = error.find(marker);
    if (at == std::string::npos) continue;
    const std::size_t begin = at + marker.size();
    return error.substr(begin, error.find('\'', begin) - begin);
  }
  return errors.empty() ? std::string() : errors.back().substr(0, 200);
}

// Throws Error(kIo) with `what` and HDF5's reason when `ok` is false.
void RequireHdf5(bool ok, const std::string& what) {
  if (ok) return;
  const std::string reason = Hdf5Reason();
  throw Error(ErrorKind::kIo, what + (reason.empty() ? std::string() : ": " + reason));
}

// Closes an HDF5 identifier when it leaves scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

template <typename T>
hid_t NativeType() {
  if constexpr (std::is_same_v<T, float>)
    return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return H5T_NATIVE_UINT16;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return H5T_NATIVE_UINT64;
  else
    static_assert(sizeof(T) == 0, "unsupported HDF5 element type");
}

// Object creation properties that keep files deterministic: no modification times.
Handle DeterministicObjectProperties(hid_t class_id) {
  Handle plist(H5Pcreate(class_id), H5Pclose);
  H5Pset_obj_track_times(plist.get(), false);
  return plist;
}

std::uint64_t ElementCount(const Dims& dims) {
  return std::accumulate(dims.begin(), dims.end(), std::uint64_t{1}, std::multiplies<>());
}

Handle VariableLengthStringType() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// Reads a string (fixed or variable length) from an attribute or dataset of one element or many.
std::vector<std::string> ReadStringData(hid_t object, hid_t stored_type, hid_t space,
                                        bool is_attribute, const std::string& where) {
  Require(H5Tget_class(stored_type) == H5T_STRING, ErrorKind::kFormat, where + " is not a string");
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  std::vector<std::string> out;
  if (count <= 0) return out;
  if (H5Tis_variable_str(stored_type) > 0) {
    Handle mem_type = VariableLengthStringType();
    std::vector<char*> raw(static_cast<std::size_t>(count), nullptr);
    const herr_t status =
        is_attribute ? H5Aread(object, mem_type.get(), raw.data())
                     : H5Dread(object, mem_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
    Require(status >= 0, ErrorKind::kFormat, where + ": cannot read strings");
    for (char* s : raw) out.emplace_back(s ? s : "");
    H5Dvlen_reclaim(mem_type.get(), space, H5P_DEFAULT, raw.data());
  } else {
    const std::size_t size = H5Tget_size(stored_type);
    Handle mem_type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem_type.get(), size);
    std::vector<char> raw(size * static_cast<std::size_t>(count));
    const herr_t status =
        is_attribute ? H5Aread(object, mem_type.get(), raw.data())
                     : H5Dread(object, mem_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data());
    Require(status >= 0, ErrorKind::kFormat, where + ": cannot read strings");
    for (hssize_t i = 0; i < count; ++i) {
      const char* begin = raw.data() + i * size;
      std::size_t length = 0;
      while (length < size && begin[length] != '\0') ++length;
      out.emplace_back(begin, length);
    }
  }
  return out;
}

}  // namespace

H5File::H5File(std::string path, std::int64_t id, bool writable)
    : path_(std::move(path)), id_(id), writable_(writable) {}

H5File H5File::OpenReadOnly(const std::string& path) {
  const Hdf5Lock lock;
  Require(std::filesystem::exists(path), ErrorKind::kNotFound, path + ": no such file");
  Require(H5Fis_hdf5(path.c_str()) > 0, ErrorKind::kFormat, path + ": not an HDF5 file");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  RequireHdf5(id >= 0, path + ": cannot open HDF5 file");
  return H5File(path, id, false);
}

H5File H5File::Create(const std::string& path, const std::string& reported_as) {
  const Hdf5Lock lock;
  // H5F_ACC_EXCL: an existing name, a symlink included, is refused rather than opened.
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  RequireHdf5(id >= 0, (reported_as.empty() ? path : reported_as) + ": cannot create HDF5 file");
  return H5File(reported_as.empty() ? path : reported_as, id, true);
}

H5File::H5File(H5File&& other) noexcept
    : path_(std::move(other.path_)), id_(other.id_), writable_(other.writable_) {
  other.id_ = -1;
}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) {
      const Hdf5Lock lock;
      H5Fclose(id_);
    }
    path_ = std::move(other.path_);
    id_ = other.id_;
    writable_ = other.writable_;
    other.id_ = -1;
  }
  return *this;
}

H5File::~H5File() {
  if (id_ >= 0) {
    const Hdf5Lock lock;
    H5Fclose(id_);
  }
}

void H5File::Close() {
  const Hdf5Lock lock;
  if (id_ < 0) return;
  const herr_t flushed = writable_ ? H5Fflush(id_, H5F_SCOPE_GLOBAL) : 0;
  const herr_t closed = H5Fclose(id_);
  id_ = -1;
  RequireHdf5(flushed >= 0 && closed >= 0, path_ + ": cannot write HDF5 file");
}

std::string H5File::Where(const std::string& object) const {
  return path_ + ": " + object;
}

bool H5File::Exists(const std::string& object) const {
  const Hdf5Lock lock;
  Require(id_ >= 0, ErrorKind::kInternal, path_ + ": file is closed");
  if (object == "/" || object.empty()) return true;
  // Check each path component, as H5Lexists requires the parents to exist.
  std::size_t pos = object[0] == '/' ? 1 : 0;
  while (true) {
    const std::size_t next = object.find('/', pos);
    const std::string prefix = object.substr(0, next);
    if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<std::string> H5File::Children(const std::string& group) const {
  const Hdf5Lock lock;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  Require(g.valid(), ErrorKind::kFormat, Where(group) + ": no such group");
  H5G_info_t info;
  Require(H5Gget_info(g.get(), &info) >= 0, ErrorKind::kFormat, Where(group) + ": unreadable");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t length =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    Require(length >= 0, ErrorKind::kFormat, Where(group) + ": unreadable member name");
    std::string name(static_cast<std::size_t>(length), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

void H5File::CreateGroup(const std::string& group) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(group) + ": file opened read-only");
  Handle gcpl = DeterministicObjectProperties(H5P_GROUP_CREATE);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(id_, group.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Gclose);
  RequireHdf5(g.valid(), Where(group) + ": cannot create group");
}

template <typename T>
void H5File::Write(const std::string& name, const T* data, const Dims& dims,
                   const DatasetOptions& options) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(name) + ": file opened read-only");
  std::vector<hsize_t> h5dims(dims.begin(), dims.end());
  Handle space(H5Screate_simple(static_cast<int>(h5dims.size()), h5dims.data(), nullptr), H5Sclose);
  Require(space.valid(), ErrorKind::kInternal, Where(name) + ": bad dataset shape");
  Handle dcpl = DeterministicObjectProperties(H5P_DATASET_CREATE);
  const std::uint64_t count = ElementCount(dims);
  if (options.gzip_level > 0 && count > 0 && !dims.empty()) {
    std::vector<hsize_t> chunk = h5dims;
    std::uint64_t row_elements = count / std::max<std::uint64_t>(dims[0], 1);
    std::uint64_t rows = options.chunk_rows;
    if (rows == 0)
      rows = std::max<std::uint64_t>(1, (1u << 16) / std::max<std::uint64_t>(row_elements, 1));
    chunk[0] = std::min<hsize_t>(std::max<hsize_t>(rows, 1), std::max<hsize_t>(h5dims[0], 1));
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.gzip_level));
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dataset(H5Dcreate2(id_, name.c_str(), NativeType<T>(), space.get(), lcpl.get(), dcpl.get(),
                            H5P_DEFAULT),
                 H5Dclose);
  RequireHdf5(dataset.valid(), Where(name) + ": cannot create dataset");
  if (count > 0) {
    RequireHdf5(H5Dwrite(dataset.get(), NativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0,
                Where(name) + ": cannot write dataset");
  }
}

void H5File::WriteStrings(const std::string& name, const std::vector<std::string>& values) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(name) + ": file opened read-only");
  hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle type = VariableLengthStringType();
  Handle dcpl = DeterministicObjectProperties(H5P_DATASET_CREATE);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dataset(
      H5Dcreate2(id_, name.c_str(), type.get(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
      H5Dclose);
  RequireHdf5(dataset.valid(), Where(name) + ": cannot create dataset");
  std::vector<const char*> raw;
  raw.reserve(values.size());
  for (const auto& v : values) raw.push_back(v.c_str());
  if (!raw.empty()) {
    RequireHdf5(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) >= 0,
                Where(name) + ": cannot write dataset");
  }
}

template <typename T>
std::vector<T> H5File::Read(const std::string& name, Dims* dims) const {
  const Hdf5Lock lock;
  Require(Exists(name), ErrorKind::kFormat, Where(name) + ": no such dataset");
  Handle dataset(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Require(dataset.valid(), ErrorKind::kFormat, Where(name) + ": not a dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  Require(rank >= 0, ErrorKind::kFormat, Where(name) + ": unreadable shape");
  std::vector<hsize_t> h5dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), h5dims.data(), nullptr);
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  Require(type_class == H5T_INTEGER || type_class == H5T_FLOAT, ErrorKind::kFormat,
          Where(name) + ": not a numeric dataset");
  Dims shape(h5dims.begin(), h5dims.end());
  std::vector<T> out(static_cast<std::size_t>(ElementCount(shape)));
  if (!out.empty()) {
    Require(H5Dread(dataset.get(), NativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0,
            ErrorKind::kFormat, Where(name) + ": cannot read dataset (corrupt or truncated file?)");
  }
  if (dims) *dims = shape;
  return out;
}

std::vector<std::string> H5File::ReadStrings(const std::string& name) const {
  const Hdf5Lock lock;
  Require(Exists(name), ErrorKind::kFormat, Where(name) + ": no such dataset");
  Handle dataset(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Require(dataset.valid(), ErrorKind::kFormat, Where(name) + ": not a dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  return ReadStringData(dataset.get(), type.get(), space.get(), false, Where(name));
}

Dims H5File::Shape(const std::string& name) const {
  const Hdf5Lock lock;
  Require(Exists(name), ErrorKind::kFormat, Where(name) + ": no such dataset");
  Handle dataset(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose);
  Require(dataset.valid(), ErrorKind::kFormat, Where(name) + ": not a dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> h5dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.get(), h5dims.data(), nullptr);
  return Dims(h5dims.begin(), h5dims.end());
}

bool H5File::HasAttribute(const std::string& object, const std::string& name) const {
  const Hdf5Lock lock;
  if (!Exists(object)) return false;
  return H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {

herr_t CollectAttributeName(hid_t, const char* name, const H5A_info_t*, void* names) {
  static_cast<std::vector<std::string>*>(names)->push_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> H5File::AttributeNames(const std::string& object) const {
  const Hdf5Lock lock;
  Require(Exists(object), ErrorKind::kFormat, Where(object) + ": no such object");
  std::vector<std::string> names;
  hsize_t index = 0;
  Require(H5Aiterate_by_name(id_, object.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index,
                             CollectAttributeName, &names, H5P_DEFAULT) >= 0,
          ErrorKind::kFormat, Where(object) + ": unreadable attributes");
  return names;
}

namespace {

template <typename T>
void WriteScalarAttribute(hid_t file, const std::string& object, const std::string& name,
                          hid_t file_type, hid_t mem_type, const T* value,
                          const std::string& where) {
  if (H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0) {
    H5Adelete_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT);
  }
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate_by_name(file, object.c_str(), name.c_str(), file_type, space.get(),
                                     H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  RequireHdf5(attribute.valid(), where + ": cannot create attribute " + name);
  RequireHdf5(H5Awrite(attribute.get(), mem_type, value) >= 0,
              where + ": cannot write attribute " + name);
}

}  // namespace

void H5File::SetAttribute(const std::string& object, const std::string& name, double value) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(object) + ": file opened read-only");
  WriteScalarAttribute(id_, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, Where(object));
}

void H5File::SetAttribute(const std::string& object, const std::string& name, std::int64_t value) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(object) + ": file opened read-only");
  WriteScalarAttribute(id_, object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, Where(object));
}

void H5File::SetAttribute(const std::string& object, const std::string& name,
                          const std::string& value) {
  const Hdf5Lock lock;
  Require(writable_, ErrorKind::kInternal, Where(object) + ": file opened read-only");
  Handle type = VariableLengthStringType();
  const char* raw = value.c_str();
  WriteScalarAttribute(id_, object, name, type.get(), type.get(), &raw, Where(object));
}

std::vector<double> H5File::AttributeDoubles(const std::string& object,
                                             const std::string& name) const {
  const Hdf5Lock lock;
  Require(HasAttribute(object, name), ErrorKind::kFormat, Where(object) + ": no attribute " + name);
  Handle attribute(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  Require(type_class == H5T_INTEGER || type_class == H5T_FLOAT, ErrorKind::kFormat,
          Where(object) + ": attribute " + name + " is not numeric");
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> out(static_cast<std::size_t>(std::max<hssize_t>(count, 0)));
  if (!out.empty()) {
    Require(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, out.data()) >= 0, ErrorKind::kFormat,
            Where(object) + ": cannot read attribute " + name);
  }
  return out;
}

double H5File::AttributeDouble(const std::string& object, const std::string& name) const {
  const std::vector<double> values = AttributeDoubles(object, name);
  Require(values.size() == 1, ErrorKind::kFormat,
          Where(object) + ": attribute " + name + " is not a single number");
  return values[0];
}

std::int64_t H5File::AttributeInt(const std::string& object, const std::string& name) const {
  const Hdf5Lock lock;
  Require(HasAttribute(object, name), ErrorKind::kFormat, Where(object) + ": no attribute " + name);
  Handle attribute(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  Require(H5Sget_simple_extent_npoints(space.get()) == 1, ErrorKind::kFormat,
          Where(object) + ": attribute " + name + " is not a single number");
  std::int64_t value = 0;
  Require(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) >= 0, ErrorKind::kFormat,
          Where(object) + ": attribute " + name + " is not an integer");
  return value;
}

std::string H5File::AttributeString(const std::string& object, const std::string& name) const {
  std::vector<std::string> values = AttributeStrings(object, name);
  Require(values.size() == 1, ErrorKind::kFormat,
          Where(object) + ": attribute " + name + " is not a single string");
  return values[0];
}

std::vector<std::string> H5File::AttributeStrings(const std::string& object,
                                                  const std::string& name) const {
  const Hdf5Lock lock;
  Require(HasAttribute(object, name), ErrorKind::kFormat, Where(object) + ": no attribute " + name);
  Handle attribute(H5Aopen_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  return ReadStringData(attribute.get(), type.get(), space.get(), true,
                        Where(object) + " attribute " + name);
}

#define CHOREO_H5_INSTANTIATE(T)                                            \
  template void H5File::Write<T>(const std::string&, const T*, const Dims&, \
                                 const DatasetOptions&);                    \
  template std::vector<T> H5File::Read<T>(const std::string&, Dims*) const;
CHOREO_H5_INSTANTIATE(float)
CHOREO_H5_INSTANTIATE(double)
CHOREO_H5_INSTANTIATE(std::int32_t)
CHOREO_H5_INSTANTIATE(std::int64_t)
CHOREO_H5_INSTANTIATE(std::uint8_t)
CHOREO_H5_INSTANTIATE(std::uint16_t)
CHOREO_H5_INSTANTIATE(std::uint32_t)
CHOREO_H5_INSTANTIATE(std::uint64_t)
#undef CHOREO_H5_INSTANTIATE

}  // namespace choreo::storage
