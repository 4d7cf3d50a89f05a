// H5File: a small RAII wrapper over the HDF5 C API, used for every HDF5 file choreo reads or
// writes (analysis output, motion files, database shards, test references).
// - Every call takes one process-wide lock: Debian's serial HDF5 is not thread-safe
//   (docs/architecture.md, "Threads"), so concurrent users are serialised rather than corrupted.
// - Files it writes are byte-for-byte deterministic: object modification times are not recorded.
// - Failures throw choreo::Error naming the file and the object, with HDF5's own reason ("No
//   space left on device"); HDF5 prints nothing itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace choreo::storage {

using Dims = std::vector<std::uint64_t>;

struct DatasetOptions {
  int gzip_level = 0;            // 0 = no compression; 1..9 = deflate with the shuffle filter
  std::uint64_t chunk_rows = 0;  // rows (first dimension) per chunk; 0 = choose automatically
};

class H5File {
 public:
  // Opens an existing file read-only.
  static H5File OpenReadOnly(const std::string& path);
  // Creates a new file for writing; an existing name (a symlink included) is refused. Writers
  // create it under a TemporaryFile name (file_util.h), then commit it; messages name
  // `reported_as` (the final name) when given.
  static H5File Create(const std::string& path, const std::string& reported_as = {});

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::string& path() const { return path_; }
  // Flushes and closes; later calls throw. The destructor closes too, but cannot report errors.
  void Close();

  // True if `object` (a group or dataset path such as "/tracks/names") exists.
  bool Exists(const std::string& object) const;
  // Names of the direct members of `group`, in HDF5's name order.
  std::vector<std::string> Children(const std::string& group = "/") const;
  void CreateGroup(const std::string& group);

  // Datasets. T is float, double, int32_t, int64_t, uint8_t, uint16_t, uint32_t or uint64_t.
  // `dims` are the dataset's dimensions (row-major); their product must equal the element count.
  template <typename T>
  void Write(const std::string& name, const T* data, const Dims& dims,
             const DatasetOptions& options = {});
  template <typename T>
  void Write(const std::string& name, const std::vector<T>& data, const Dims& dims,
             const DatasetOptions& options = {}) {
    Write(name, data.data(), dims, options);
  }
  template <typename T>
  void Write(const std::string& name, const std::vector<T>& data) {
    Write(name, data.data(), Dims{data.size()});
  }
  void WriteStrings(const std::string& name, const std::vector<std::string>& values);

  // Reads a whole dataset, converting from the stored numeric type to T. `dims`, if given,
  // receives the shape.
  template <typename T>
  std::vector<T> Read(const std::string& name, Dims* dims = nullptr) const;
  std::vector<std::string> ReadStrings(const std::string& name) const;
  Dims Shape(const std::string& name) const;

  // Attributes of the group or dataset `object` ("/" for the file).
  bool HasAttribute(const std::string& object, const std::string& name) const;
  // Names of the attributes of `object`, in name order.
  std::vector<std::string> AttributeNames(const std::string& object) const;
  void SetAttribute(const std::string& object, const std::string& name, double value);
  void SetAttribute(const std::string& object, const std::string& name, std::int64_t value);
  void SetAttribute(const std::string& object, const std::string& name, const std::string& value);
  void SetAttribute(const std::string& object, const std::string& name, const char* value) {
    SetAttribute(object, name, std::string(value));
  }
  double AttributeDouble(const std::string& object, const std::string& name) const;
  std::int64_t AttributeInt(const std::string& object, const std::string& name) const;
  std::string AttributeString(const std::string& object, const std::string& name) const;
  // A string attribute of any length (e.g. h5py's array of str) as strings.
  std::vector<std::string> AttributeStrings(const std::string& object,
                                            const std::string& name) const;
  // A numeric attribute of any length (e.g. an array attribute) as doubles.
  std::vector<double> AttributeDoubles(const std::string& object, const std::string& name) const;

 private:
  H5File(std::string path, std::int64_t id, bool writable);
  std::string Where(const std::string& object) const;  // "file.h5: /object"

  std::string path_;
  std::int64_t id_ = -1;
  bool writable_ = false;
};

}  // namespace choreo::storage
