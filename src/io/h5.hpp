// Thin RAII layer over the HDF5 C API: owning handles, typed attribute and
// dataset helpers, and conversion of every HDF5 failure into
// io::IoError with one line naming the file and what failed.
// Only double, int and std::int64_t numbers and UTF-8 strings are used.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

// io::IoError: any failure reading or writing a granflow file, with a
// one-line message naming the file.
#include "io/io_error.hpp"

namespace granflow::io::h5 {

// ---- owning handles ------------------------------------------------------

template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: lets handles go straight into C calls
  explicit operator bool() const { return id_ >= 0; }

  // Closes now; false if HDF5 reported an error (a file close writes
  // metadata, so callers that must know the data is safe check this).
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = Close(id_);
    id_ = H5I_INVALID_HID;
    return status >= 0;
  }

 private:
  void reset() noexcept {
    if (id_ >= 0) Close(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<&H5Fclose>;
using Group = Handle<&H5Gclose>;
using Dataset = Handle<&H5Dclose>;
using Dataspace = Handle<&H5Sclose>;
using Attribute = Handle<&H5Aclose>;
using Datatype = Handle<&H5Tclose>;
using PropList = Handle<&H5Pclose>;

// ---- errors --------------------------------------------------------------

// HDF5 prints its whole error stack to stderr by default; granflow reports
// one line instead. Called before every file open/create (cheap, idempotent).
inline void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The most specific entry of the current HDF5 error stack: the OS message
// when HDF5 recorded one ("No space left on device"), else the short minor
// message ("Can't open object"). Must run before any other HDF5 call, since
// every API call clears the stack.
inline std::string error_detail() {
  struct Innermost {
    hid_t minor = H5I_INVALID_HID;
    std::string desc;
  } found;
  auto visit = [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
    if (n == 0) {
      auto* f = static_cast<Innermost*>(data);
      f->minor = err->min_num;
      f->desc = err->desc ? err->desc : "";
    }
    return 0;
  };
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &found) < 0) return {};
  const std::string_view key = "error message = '";
  if (auto at = found.desc.find(key); at != std::string::npos) {
    const auto begin = at + key.size();
    const auto end = found.desc.find('\'', begin);
    if (end != std::string::npos) return found.desc.substr(begin, end - begin);
  }
  if (found.minor < 0) return {};
  char text[256] = {};
  if (H5Eget_msg(found.minor, nullptr, text, sizeof text) < 0) return {};
  return text;
}

inline std::string file_name(hid_t obj) {
  const ssize_t n = H5Fget_name(obj, nullptr, 0);
  if (n < 0) return "?";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Fget_name(obj, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

inline std::string object_name(hid_t obj) {
  const ssize_t n = H5Iget_name(obj, nullptr, 0);
  if (n <= 0) return "?";
  std::string name(static_cast<std::size_t>(n) + 1, '\0');
  H5Iget_name(obj, name.data(), name.size());
  name.resize(static_cast<std::size_t>(n));
  return name;
}

// Throws "'<file of loc>': <what> (<HDF5 detail>)".
[[noreturn]] inline void fail(hid_t loc, std::string_view what) {
  const std::string detail = error_detail();  // first: later calls reset the stack
  std::string message = fmt::format("'{}': {}", file_name(loc), what);
  if (!detail.empty()) message += fmt::format(" ({})", detail);
  throw IoError(message);
}

// Throws "'<file>': cannot <verb> <object path> (<detail>)" for an open object.
[[noreturn]] inline void fail_on(hid_t obj, std::string_view verb) {
  const std::string detail = error_detail();
  std::string message = fmt::format("'{}': cannot {} {}", file_name(obj), verb, object_name(obj));
  if (!detail.empty()) message += fmt::format(" ({})", detail);
  throw IoError(message);
}

inline void check(herr_t status, hid_t loc, std::string_view what) {
  if (status < 0) fail(loc, what);
}

// ---- types ---------------------------------------------------------------

template <class T>
concept Number = std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, std::int64_t> ||
    std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint8_t>;

template <Number T>
hid_t memory_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_NATIVE_INT;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else
    return H5T_NATIVE_INT64;
}

// Fixed little-endian file types, so files are identical across machines.
template <Number T>
hid_t file_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_IEEE_F64LE;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_STD_I32LE;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_STD_U32LE;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_STD_U8LE;
  else
    return H5T_STD_I64LE;
}

inline Datatype string_type(std::size_t size) {
  Datatype type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, size);
  H5Tset_cset(type, H5T_CSET_UTF8);
  return type;
}

// A fixed-length string type of exactly the text's bytes. granflow writes
// no variable-length strings: reading one goes through HDF5's global heap,
// whose reader loops forever on some damaged files (HDF5 1.10.8), where a
// fixed-length string is read in place.
inline Datatype fixed_string_type(const std::string& text) {
  Datatype type = string_type(std::max<std::size_t>(1, text.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  return type;
}

// ---- dataspaces ----------------------------------------------------------

inline Dataspace simple_space(const std::vector<hsize_t>& dims, const std::vector<hsize_t>* max_dims = nullptr) {
  return Dataspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims ? max_dims->data() : nullptr));
}

inline Dataspace scalar_space() { return Dataspace(H5Screate(H5S_SCALAR)); }

inline std::vector<hsize_t> extent(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? static_cast<std::size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

// Saturates instead of wrapping, so a forged shape cannot look small.
inline hsize_t element_count(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) {
    if (d != 0 && n > std::numeric_limits<hsize_t>::max() / d) return std::numeric_limits<hsize_t>::max();
    n *= d;
  }
  return n;
}

// ---- files ---------------------------------------------------------------

inline PropList file_access() {
  PropList fapl(H5Pcreate(H5P_FILE_ACCESS));
  // Closing the file really closes it, so a following fsync sees all data.
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  // A file of the 1.10 format (as granflow wrote run files until 2026-12)
  // whose writer was killed keeps its "open for write" flags, and HDF5
  // then refuses to open it at all. This is h5clear's own fapl property:
  // a read ignores the flags, a writable open clears them.
  hbool_t clear_status_flags = true;
  if (H5Pexist(fapl, "clear_status_flags") > 0) H5Pset(fapl, "clear_status_flags", &clear_status_flags);
#if (H5_VERS_MAJOR == 1 && H5_VERS_MINOR == 10 && H5_VERS_RELEASE >= 7) || H5_VERSION_GE(1, 12, 1)
  // Keep locking, but do not fail on file systems without flock (NFS, Lustre).
  H5Pset_file_locking(fapl, true, true);
#endif
  return fapl;
}

inline File open_file(const std::filesystem::path& path, bool writable) {
  silence_errors();
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(fmt::format("cannot open '{}': no such file", name));
  const htri_t is_hdf5 = H5Fis_hdf5(name.c_str());
  if (is_hdf5 == 0) throw IoError(fmt::format("cannot open '{}': not an HDF5 file", name));
  if (is_hdf5 < 0) throw IoError(fmt::format("cannot open '{}': cannot read it ({})", name, error_detail()));
  PropList fapl = file_access();
  File file(H5Fopen(name.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl));
  if (!file) throw IoError(fmt::format("cannot open '{}'{}: {}", name, writable ? " for writing" : "", error_detail()));
  return file;
}

// truncate=false refuses an existing file (H5F_ACC_EXCL, race free).
inline File create_file(const std::filesystem::path& path, bool truncate) {
  silence_errors();
  const std::string name = path.string();
  PropList fapl = file_access();
  // The 1.8 format (superblock 2): it has no "open for write" flags, which
  // the 1.10 format leaves set when a writer is killed, so that no reader
  // (h5py, h5dump, resume) opens the file again. Its chunk indices are v1
  // B-trees; a node of 2 x kChunkBtreeRank entries keeps each one small in
  // the metadata cache (the default 64 entries took 17 KB per dataset).
  if (H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0)
    throw IoError(fmt::format("cannot create '{}': cannot set the file format version ({})", name, error_detail()));
  PropList fcpl(H5Pcreate(H5P_FILE_CREATE));
  constexpr unsigned kChunkBtreeRank = 4;
  if (H5Pset_istore_k(fcpl, kChunkBtreeRank) < 0)
    throw IoError(fmt::format("cannot create '{}': cannot set the chunk index size ({})", name, error_detail()));
  File file(H5Fcreate(name.c_str(), truncate ? H5F_ACC_TRUNC : H5F_ACC_EXCL, fcpl, fapl));
  if (!file) throw IoError(fmt::format("cannot create '{}': {}", name, error_detail()));
  return file;
}

// ---- groups --------------------------------------------------------------

// True if every component of the absolute or relative path exists.
inline bool exists(hid_t loc, std::string_view path) {
  std::size_t end = path.starts_with('/') ? 1 : 0;
  while (end < path.size()) {
    end = path.find('/', end + 1);
    if (end == std::string_view::npos) end = path.size();
    const std::string prefix(path.substr(0, end));
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

// Creates the group and any missing parents. track_attribute_order keeps
// attributes in creation order (HDF5 lists them by name otherwise).
inline Group create_group(hid_t loc, const std::string& path, bool track_attribute_order = false) {
  PropList lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl, 1);
  PropList gcpl(H5Pcreate(H5P_GROUP_CREATE));
  if (track_attribute_order) H5Pset_attr_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  Group group(H5Gcreate2(loc, path.c_str(), lcpl, gcpl, H5P_DEFAULT));
  if (!group) fail(loc, fmt::format("cannot create group {}", path));
  return group;
}

inline Group open_group(hid_t loc, const std::string& path) {
  Group group(H5Gopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!group) fail(loc, fmt::format("cannot open group {}", path));
  return group;
}

// ---- attributes ----------------------------------------------------------

inline void write_attribute_raw(hid_t loc, const std::string& name, hid_t file_t, hid_t space, hid_t mem_t,
                                const void* data) {
  Attribute attr(H5Acreate2(loc, name.c_str(), file_t, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr) fail(loc, fmt::format("cannot create attribute '{}'", name));
  check(H5Awrite(attr, mem_t, data), loc, fmt::format("cannot write attribute '{}'", name));
}

template <Number T>
void write_attribute(hid_t loc, const std::string& name, T value) {
  write_attribute_raw(loc, name, file_type<T>(), scalar_space(), memory_type<T>(), &value);
}

template <Number T>
void write_attribute(hid_t loc, const std::string& name, const std::vector<T>& values) {
  const Dataspace space = simple_space({values.size()});
  write_attribute_raw(loc, name, file_type<T>(), space, memory_type<T>(), values.data());
}

inline void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
  const Datatype type = fixed_string_type(value);
  const std::string text = value.empty() ? std::string(1, '\0') : value;
  write_attribute_raw(loc, name, type, scalar_space(), type, text.data());
}

// A fixed-length string array (H5MD's "boundary" is one).
inline void write_attribute(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::string packed(width * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) packed.replace(i * width, values[i].size(), values[i]);
  const Datatype type = string_type(width);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const Dataspace space = simple_space({values.size()});
  write_attribute_raw(loc, name, type, space, type, packed.data());
}

inline bool has_attribute(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

// Reads a scalar string stored either variable- or fixed-length; `read`
// does the H5Aread/H5Dread with the given memory type.
template <class ReadFn>
std::string read_string_value(hid_t file_t, ReadFn read) {
  if (H5Tget_class(file_t) != H5T_STRING) return {};
  if (H5Tis_variable_str(file_t) > 0) {
    Datatype mem(H5Tcopy(file_t));
    char* text = nullptr;
    if (!read(mem.get(), static_cast<void*>(&text))) return {};
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(file_t);
  Datatype mem(H5Tcopy(file_t));
  std::string value(size, '\0');
  if (!read(mem.get(), static_cast<void*>(value.data()))) return {};
  value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
  return value;
}

// The size in bytes of the file holding `object`: no dataset or attribute of
// an uncompressed file holds more, so a declared shape beyond it is forged
// or damaged, and is refused before anything is allocated for it.
inline hsize_t file_size_of(hid_t object) {
  const File file(H5Iget_file_id(object));
  hsize_t size = 0;
  if (!file || H5Fget_filesize(file, &size) < 0) fail(object, "cannot get the size of the file");
  return size;
}

inline void require_fits_in_file(hid_t object, hsize_t count, std::size_t element_bytes, const std::string& what) {
  const hsize_t size = file_size_of(object);
  if (element_bytes > 0 && count > size / element_bytes)
    fail(object, fmt::format("{} declares {} values of {} bytes, more than the file ({} bytes) holds: the file "
                             "is damaged",
                             what, count, element_bytes, size));
}

// T is a Number or std::string; the stored type is converted by HDF5. The
// attribute must hold exactly one value (an array where one is read would
// overflow the value read into).
template <class T>
T read_attribute(hid_t loc, const std::string& name) {
  Attribute attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT));
  if (!attr) fail(loc, fmt::format("{} has no attribute '{}'", object_name(loc), name));
  {
    const Dataspace space(H5Aget_space(attr));
    const hssize_t points = space ? H5Sget_simple_extent_npoints(space) : -1;
    if (points != 1)
      fail(loc, fmt::format("attribute '{}' of {} holds {} values; one is expected", name, object_name(loc),
                            points < 0 ? std::string("unreadable") : std::to_string(points)));
  }
  if constexpr (std::is_same_v<T, std::string>) {
    const Datatype type(H5Aget_type(attr));
    if (H5Tget_class(type) != H5T_STRING)
      fail(loc, fmt::format("attribute '{}' of {} is not a string", name, object_name(loc)));
    require_fits_in_file(loc, H5Tget_size(type), 1, fmt::format("attribute '{}'", name));
    bool ok = true;
    std::string value = read_string_value(type, [&](hid_t mem, void* buf) {
      ok = H5Aread(attr, mem, buf) >= 0;
      return ok;
    });
    if (!ok) fail(loc, fmt::format("cannot read attribute '{}'", name));
    return value;
  } else {
    T value{};
    check(H5Aread(attr, memory_type<T>(), &value), loc, fmt::format("cannot read attribute '{}'", name));
    return value;
  }
}

// A fixed-length string array attribute, as write_attribute stores one.
inline std::vector<std::string> read_string_array_attribute(hid_t loc, const std::string& name) {
  Attribute attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT));
  if (!attr) fail(loc, fmt::format("{} has no attribute '{}'", object_name(loc), name));
  const Datatype type(H5Aget_type(attr));
  if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0)
    fail(loc, fmt::format("attribute '{}' of {} is not a fixed-length string array", name, object_name(loc)));
  const Dataspace space(H5Aget_space(attr));
  const hssize_t points = H5Sget_simple_extent_npoints(space);
  if (points < 0) fail(loc, fmt::format("cannot read the shape of attribute '{}'", name));
  const auto count = static_cast<std::size_t>(points);
  const std::size_t width = H5Tget_size(type);
  require_fits_in_file(loc, hsize_t(count) * width, 1, fmt::format("attribute '{}'", name));
  std::string packed(width * count, '\0');
  check(H5Aread(attr, type, packed.data()), loc, fmt::format("cannot read attribute '{}'", name));
  std::vector<std::string> values;
  for (std::size_t i = 0; i < count; ++i) {
    std::string v = packed.substr(i * width, width);
    values.push_back(v.substr(0, v.find('\0')));
  }
  return values;
}

// Attribute names in creation order when the object tracks it, else by name.
inline std::vector<std::string> attribute_names(hid_t loc) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  if (H5Aiterate2(loc, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, collect, &names) >= 0) return names;
  names.clear();
  check(H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names), loc,
        fmt::format("cannot list attributes of {}", object_name(loc)));
  return names;
}

// ---- datasets ------------------------------------------------------------

inline Dataset open_dataset(hid_t loc, const std::string& path) {
  Dataset dset(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!dset) fail(loc, fmt::format("cannot open dataset {}", path));
  return dset;
}

inline std::vector<hsize_t> shape(hid_t dset) {
  const Dataspace space(H5Dget_space(dset));
  if (!space) fail_on(dset, "get the shape of");
  return extent(space);
}

// The length along the first axis; a scalar dataset, where an array is
// expected, is refused by name.
inline hsize_t rows(hid_t dset) {
  const std::vector<hsize_t> dims = shape(dset);
  if (dims.empty()) fail(dset, fmt::format("{} holds a single value; an array is expected", object_name(dset)));
  return dims.front();
}

// An empty dataset of shape [0, row...] that grows along the first axis,
// stored in chunks of chunk_rows rows.
template <Number T>
Dataset create_extendible(hid_t loc, const std::string& path, const std::vector<hsize_t>& row, hsize_t chunk_rows) {
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (hsize_t r : row) {
    dims.push_back(r);
    max_dims.push_back(r);
    chunk.push_back(r);
  }
  const Dataspace space = simple_space(dims, &max_dims);
  PropList dcpl(H5Pcreate(H5P_DATASET_CREATE));
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), loc,
        fmt::format("cannot set chunking of {}", path));
  // Every row is written before it is read, so none needs a fill value;
  // with one, HDF5 stages a new chunk larger than its cache (a frame) in a
  // buffer its free lists keep, instead of writing it from the caller's array.
  check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), loc, fmt::format("cannot set the fill time of {}", path));
  Dataset dset(H5Dcreate2(loc, path.c_str(), file_type<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  if (!dset) fail(loc, fmt::format("cannot create dataset {}", path));
  return dset;
}

// Shrinks or grows an extendible dataset to `rows` rows along axis 0.
inline void resize_rows(hid_t dset, hsize_t rows) {
  std::vector<hsize_t> dims = shape(dset);
  dims.at(0) = rows;
  if (H5Dset_extent(dset, dims.data()) < 0) fail_on(dset, "resize");
}

// The file and memory dataspaces selecting rows [first, first+count) and,
// with part_count > 0, of each only entries [part_first, part_first +
// part_count) along axis 1 (one block of a frame's particles).
inline std::pair<Dataspace, Dataspace> row_selection(hid_t dset, hsize_t first, hsize_t count, hsize_t part_first = 0,
                                                     hsize_t part_count = 0) {
  Dataspace file_space(H5Dget_space(dset));
  if (!file_space) fail_on(dset, "get the shape of");
  std::vector<hsize_t> start(extent(file_space).size(), 0), size = extent(file_space);
  if (size.empty() || (part_count > 0 && size.size() < 2))
    fail(dset,
         fmt::format("{} holds a single value or too few axes; rows of an array are expected", object_name(dset)));
  start.at(0) = first;
  size.at(0) = count;
  if (part_count > 0) {
    start.at(1) = part_first;
    size.at(1) = part_count;
  }
  if (H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, size.data(), nullptr) < 0)
    fail_on(dset, "select rows of");
  return {std::move(file_space), simple_space(size)};
}

// Writes `count` rows (count * row size values of T) starting at row
// `first`, or with part_count > 0 only that part of each (row_selection).
template <Number T>
void write_rows(hid_t dset, hsize_t first, const T* data, hsize_t count, hsize_t part_first = 0,
                hsize_t part_count = 0) {
  if (count == 0) return;
  const auto [file_space, mem_space] = row_selection(dset, first, count, part_first, part_count);
  if (H5Dwrite(dset, memory_type<T>(), mem_space, file_space, H5P_DEFAULT, data) < 0) fail_on(dset, "write");
}

template <Number T>
void append_rows(hid_t dset, const T* data, hsize_t count) {
  if (count == 0) return;
  const hsize_t first = shape(dset).at(0);
  resize_rows(dset, first + count);
  write_rows(dset, first, data, count);
}

// A dataset's stored element size, for require_fits_in_file.
inline std::size_t stored_element_bytes(hid_t dset) {
  const Datatype type(H5Dget_type(dset));
  return type ? H5Tget_size(type) : 0;
}

template <Number T>
std::vector<T> read_rows(hid_t dset, hsize_t first, hsize_t count) {
  const auto [file_space, mem_space] = row_selection(dset, first, count);
  require_fits_in_file(dset, element_count(extent(mem_space)), stored_element_bytes(dset), "a row selection");
  std::vector<T> values(element_count(extent(mem_space)));
  if (values.empty()) return values;
  if (H5Dread(dset, memory_type<T>(), mem_space, file_space, H5P_DEFAULT, values.data()) < 0) fail_on(dset, "read");
  return values;
}

template <Number T>
std::vector<T> read_all(hid_t dset) {
  require_fits_in_file(dset, element_count(shape(dset)), stored_element_bytes(dset), "the dataset");
  std::vector<T> values(element_count(shape(dset)));
  if (values.empty()) return values;
  if (H5Dread(dset, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) fail_on(dset, "read");
  return values;
}

template <Number T>
std::vector<T> read_all(hid_t loc, const std::string& path) {
  return read_all<T>(open_dataset(loc, path));
}

// Transfer properties with a 4 KB conversion buffer: HDF5 converts text,
// or numbers of another type, through a buffer of 1 MB by default, which
// its free lists then keep.
inline PropList small_transfer() {
  PropList dxpl(H5Pcreate(H5P_DATASET_XFER));
  H5Pset_buffer(dxpl, 4096, nullptr, nullptr);
  return dxpl;
}

// A fixed-size (contiguous) dataset of file type FileT (HDF5 converts the
// values); values.size() must equal prod(dims).
template <Number FileT, Number T>
void write_dataset_as(hid_t loc, const std::string& path, const std::vector<hsize_t>& dims, std::span<const T> values) {
  const Dataspace space = simple_space(dims);
  Dataset dset(H5Dcreate2(loc, path.c_str(), file_type<FileT>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!dset) fail(loc, fmt::format("cannot create dataset {}", path));
  if (values.empty()) return;
  // Only a conversion uses the transfer buffer (small_transfer).
  const PropList dxpl = std::is_same_v<FileT, T> ? PropList() : small_transfer();
  if (H5Dwrite(dset, memory_type<T>(), H5S_ALL, H5S_ALL, dxpl ? hid_t(dxpl) : H5P_DEFAULT, values.data()) < 0)
    fail_on(dset, "write");
}
template <Number T>
void write_dataset(hid_t loc, const std::string& path, const std::vector<hsize_t>& dims, std::span<const T> values) {
  write_dataset_as<T>(loc, path, dims, values);
}
template <Number T>
void write_dataset(hid_t loc, const std::string& path, const std::vector<hsize_t>& dims, const std::vector<T>& values) {
  write_dataset(loc, path, dims, std::span<const T>(values));
}

// A scalar fixed-length string dataset (for text too long for comfort in an
// attribute, such as the full config).
inline void write_string_dataset(hid_t loc, const std::string& path, const std::string& value) {
  const Datatype type = fixed_string_type(value);
  Dataset dset(H5Dcreate2(loc, path.c_str(), type, scalar_space(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!dset) fail(loc, fmt::format("cannot create dataset {}", path));
  const std::string text = value.empty() ? std::string(1, '\0') : value;
  if (H5Dwrite(dset, type, H5S_ALL, H5S_ALL, small_transfer(), text.data()) < 0) fail_on(dset, "write");
}

inline std::string read_string_dataset(hid_t loc, const std::string& path) {
  const Dataset dset = open_dataset(loc, path);
  const Datatype type(H5Dget_type(dset));
  if (H5Tget_class(type) != H5T_STRING) fail_on(dset, "read as text");
  require_fits_in_file(dset, H5Tget_size(type), 1, fmt::format("the text of {}", path));
  bool ok = true;
  std::string value = read_string_value(type, [&](hid_t mem, void* buf) {
    ok = H5Dread(dset, mem, H5S_ALL, H5S_ALL, small_transfer(), buf) >= 0;
    return ok;
  });
  if (!ok) fail_on(dset, "read");
  return value;
}

// "1.10.8": the HDF5 library actually linked.
inline std::string library_version() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return fmt::format("{}.{}.{}", major, minor, release);
}

}  // namespace granflow::io::h5
