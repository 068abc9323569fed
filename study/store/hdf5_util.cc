#include "study/store/hdf5_util.h"

#include <algorithm>
#include <cstring>

#include "study/store/result_store.h"

namespace interlock {
namespace {

herr_t CollectInnermost(unsigned depth, const H5E_error2_t* error, void* data) {
  auto* text = static_cast<std::string*>(data);
  // Walking upward, depth 0 is the innermost (most specific) error.
  if (depth == 0 && error != nullptr && error->desc != nullptr) *text = error->desc;
  return 0;
}

std::string Hdf5ErrorText() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, CollectInnermost, &text);
  H5Eclear2(H5E_DEFAULT);
  return text.empty() ? "HDF5 error" : text;
}

Hid StringType() {
  Hid type(Check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  Check(H5Tset_size(type.get(), H5T_VARIABLE), "string type size");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string type character set");
  return type;
}

Hid ScalarSpace() { return Hid(Check(H5Screate(H5S_SCALAR), "scalar dataspace"), H5Sclose); }

// Empty arrays get a null dataspace for attributes (HDF5 refuses zero-sized attributes in some
// versions) and a zero-length simple one for datasets (h5py reads it as an empty array).
Hid VectorSpace(std::size_t size, bool for_attribute) {
  if (size == 0 && for_attribute) {
    return Hid(Check(H5Screate(H5S_NULL), "null dataspace"), H5Sclose);
  }
  const hsize_t dims[1] = {static_cast<hsize_t>(size)};
  return Hid(Check(H5Screate_simple(1, dims, nullptr), "dataspace"), H5Sclose);
}

Hid NewAttribute(hid_t object, const std::string& name, hid_t type, hid_t space) {
  return Hid(Check(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                   "create attribute '" + name + "'"),
             H5Aclose);
}

Hid OpenAttribute(hid_t object, const std::string& name) {
  if (!AttributeExists(object, name)) throw StoreError("attribute '" + name + "' is missing");
  return Hid(Check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute '" + name + "'"),
             H5Aclose);
}

Hid OpenDataset(hid_t parent, const std::string& name) {
  if (!LinkExists(parent, name)) throw StoreError("dataset '" + name + "' is missing");
  return Hid(Check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset '" + name + "'"),
             H5Dclose);
}

// Number of elements of a 1-D (or null or scalar) dataspace; StoreError for other ranks.
std::size_t ElementCount(hid_t space, const std::string& name, int expected_rank = 1) {
  const H5S_class_t kind = H5Sget_simple_extent_type(space);
  if (kind == H5S_NULL) return 0;
  if (kind == H5S_SCALAR) return 1;
  const int rank = Check(H5Sget_simple_extent_ndims(space), "rank of '" + name + "'");
  if (rank != expected_rank) {
    throw StoreError("'" + name + "' has rank " + std::to_string(rank) + ", expected " +
                     std::to_string(expected_rank));
  }
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  if (count < 0) throw StoreError("size of '" + name + "': " + Hdf5ErrorText());
  return static_cast<std::size_t>(count);
}

template <typename T>
void WriteNumericDataset(hid_t parent, const std::string& name, const std::vector<T>& values,
                         hid_t file_type, hid_t memory_type) {
  Hid space = VectorSpace(values.size(), false);
  Hid dataset(Check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset '" + name + "'"),
              H5Dclose);
  if (!values.empty()) {
    Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "write dataset '" + name + "'");
  }
}

template <typename T>
std::vector<T> ReadNumericDataset(hid_t parent, const std::string& name, hid_t memory_type) {
  Hid dataset = OpenDataset(parent, name);
  Hid space(Check(H5Dget_space(dataset.get()), "dataspace of '" + name + "'"), H5Sclose);
  std::vector<T> values(ElementCount(space.get(), name));
  if (!values.empty()) {
    Check(H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "read dataset '" + name + "'");
  }
  return values;
}

// Reads a string-typed attribute or dataset (variable- or fixed-length) through `read`.
template <typename ReadFunction>
std::vector<std::string> ReadStringValues(hid_t type, hid_t space, std::size_t count,
                                          const std::string& name, ReadFunction read) {
  if (H5Tget_class(type) != H5T_STRING) throw StoreError("'" + name + "' is not a string");
  std::vector<std::string> values;
  if (count == 0) return values;
  const htri_t variable = Check(H5Tis_variable_str(type), "string kind of '" + name + "'");
  if (variable > 0) {
    Hid memory = StringType();
    // Same character set as the file's (ASCII or UTF-8): HDF5 converts neither to the other.
    Check(H5Tset_cset(memory.get(), H5Tget_cset(type)), "string character set");
    std::vector<char*> pointers(count, nullptr);
    Check(read(memory.get(), pointers.data()), "read '" + name + "'");
    for (char* pointer : pointers) values.emplace_back(pointer != nullptr ? pointer : "");
    H5Dvlen_reclaim(memory.get(), space, H5P_DEFAULT, pointers.data());
  } else {
    const std::size_t size = H5Tget_size(type);
    if (size == 0) throw StoreError("'" + name + "' has a zero string size");
    Hid memory(Check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
    Check(H5Tset_size(memory.get(), size), "string type size");
    std::vector<char> buffer(count * size);
    Check(read(memory.get(), buffer.data()), "read '" + name + "'");
    for (std::size_t i = 0; i < count; ++i) {
      const char* begin = buffer.data() + i * size;
      values.emplace_back(begin, strnlen(begin, size));
    }
  }
  return values;
}

}  // namespace

void DisableHdf5ErrorPrinting() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Hdf5Quiet::Hdf5Quiet() {
  if (H5Eget_auto2(H5E_DEFAULT, &function_, &data_) >= 0) restore_ = true;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Hdf5Quiet::~Hdf5Quiet() {
  if (restore_) H5Eset_auto2(H5E_DEFAULT, function_, data_);
}

Hid& Hid::operator=(Hid&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = -1;
  }
  return *this;
}

void Hid::Reset() {
  if (id_ >= 0 && closer_ != nullptr) closer_(id_);
  id_ = -1;
}

void Hid::Close(const std::string& what) {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = -1;
  Check(closer_(id), what);
}

hid_t Check(hid_t status, const std::string& what) {
  if (status < 0) throw StoreError(what + ": " + Hdf5ErrorText());
  return status;
}

Hid CreateGroup(hid_t parent, const std::string& name, bool track_order) {
  Hid properties(Check(H5Pcreate(H5P_GROUP_CREATE), "group properties"), H5Pclose);
  if (track_order) {
    Check(
        H5Pset_link_creation_order(properties.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
        "group creation order");
  }
  return Hid(Check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                   "create group '" + name + "'"),
             H5Gclose);
}

Hid OpenGroup(hid_t parent, const std::string& name) {
  if (!LinkExists(parent, name)) throw StoreError("group '" + name + "' is missing");
  return Hid(Check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group '" + name + "'"),
             H5Gclose);
}

bool LinkExists(hid_t parent, const std::string& name) {
  return Check(H5Lexists(parent, name.c_str(), H5P_DEFAULT), "look up '" + name + "'") > 0;
}

void WriteAttribute(hid_t object, const std::string& name, const std::string& value) {
  Hid type = StringType();
  Hid space = ScalarSpace();
  Hid attribute = NewAttribute(object, name, type.get(), space.get());
  const char* pointer = value.c_str();
  Check(H5Awrite(attribute.get(), type.get(), &pointer), "write attribute '" + name + "'");
}

void WriteAttribute(hid_t object, const std::string& name, std::int64_t value) {
  Hid space = ScalarSpace();
  Hid attribute = NewAttribute(object, name, H5T_STD_I64LE, space.get());
  Check(H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value), "write attribute '" + name + "'");
}

void WriteAttribute(hid_t object, const std::string& name, std::uint64_t value) {
  Hid space = ScalarSpace();
  Hid attribute = NewAttribute(object, name, H5T_STD_U64LE, space.get());
  Check(H5Awrite(attribute.get(), H5T_NATIVE_UINT64, &value), "write attribute '" + name + "'");
}

void WriteAttribute(hid_t object, const std::string& name, double value) {
  Hid space = ScalarSpace();
  Hid attribute = NewAttribute(object, name, H5T_IEEE_F64LE, space.get());
  Check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), "write attribute '" + name + "'");
}

void WriteAttribute(hid_t object, const std::string& name,
                    const std::vector<std::uint64_t>& values) {
  Hid space = VectorSpace(values.size(), true);
  Hid attribute = NewAttribute(object, name, H5T_STD_U64LE, space.get());
  if (!values.empty()) {
    Check(H5Awrite(attribute.get(), H5T_NATIVE_UINT64, values.data()),
          "write attribute '" + name + "'");
  }
}

bool AttributeExists(hid_t object, const std::string& name) {
  return Check(H5Aexists(object, name.c_str()), "look up attribute '" + name + "'") > 0;
}

std::string ReadStringAttribute(hid_t object, const std::string& name) {
  Hid attribute = OpenAttribute(object, name);
  Hid type(Check(H5Aget_type(attribute.get()), "type of '" + name + "'"), H5Tclose);
  Hid space(Check(H5Aget_space(attribute.get()), "dataspace of '" + name + "'"), H5Sclose);
  const std::size_t count = ElementCount(space.get(), name);
  if (count != 1) throw StoreError("attribute '" + name + "' is not a single string");
  const hid_t id = attribute.get();
  return ReadStringValues(type.get(), space.get(), count, name,
                          [id](hid_t memory, void* buffer) {
                            return static_cast<hid_t>(H5Aread(id, memory, buffer));
                          })
      .front();
}

std::int64_t ReadInt64Attribute(hid_t object, const std::string& name) {
  Hid attribute = OpenAttribute(object, name);
  Hid type(Check(H5Aget_type(attribute.get()), "type of '" + name + "'"), H5Tclose);
  Hid space(Check(H5Aget_space(attribute.get()), "dataspace of '" + name + "'"), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER || ElementCount(space.get(), name) != 1) {
    throw StoreError("attribute '" + name + "' is not an integer");
  }
  std::int64_t value = 0;
  Check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), "read attribute '" + name + "'");
  return value;
}

std::uint64_t ReadUint64Attribute(hid_t object, const std::string& name) {
  const std::vector<std::uint64_t> values = ReadUint64ArrayAttribute(object, name);
  if (values.size() != 1) throw StoreError("attribute '" + name + "' is not a single integer");
  return values.front();
}

double ReadDoubleAttribute(hid_t object, const std::string& name) {
  Hid attribute = OpenAttribute(object, name);
  Hid type(Check(H5Aget_type(attribute.get()), "type of '" + name + "'"), H5Tclose);
  Hid space(Check(H5Aget_space(attribute.get()), "dataspace of '" + name + "'"), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT || ElementCount(space.get(), name) != 1) {
    throw StoreError("attribute '" + name + "' is not a floating-point number");
  }
  double value = 0.0;
  Check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), "read attribute '" + name + "'");
  return value;
}

std::vector<std::uint64_t> ReadUint64ArrayAttribute(hid_t object, const std::string& name) {
  Hid attribute = OpenAttribute(object, name);
  Hid type(Check(H5Aget_type(attribute.get()), "type of '" + name + "'"), H5Tclose);
  Hid space(Check(H5Aget_space(attribute.get()), "dataspace of '" + name + "'"), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) {
    throw StoreError("attribute '" + name + "' is not an integer array");
  }
  std::vector<std::uint64_t> values(ElementCount(space.get(), name));
  if (!values.empty()) {
    Check(H5Aread(attribute.get(), H5T_NATIVE_UINT64, values.data()),
          "read attribute '" + name + "'");
  }
  return values;
}

namespace {

herr_t CollectAttributeName(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> AttributeNames(hid_t object) {
  std::vector<std::string> names;
  hsize_t position = 0;
  Check(H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &position, CollectAttributeName, &names),
        "list attributes");
  return names;
}

void WriteDataset(hid_t parent, const std::string& name, const std::vector<double>& values) {
  WriteNumericDataset(parent, name, values, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values) {
  WriteNumericDataset(parent, name, values, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::uint64_t>& values) {
  WriteNumericDataset(parent, name, values, H5T_STD_U64LE, H5T_NATIVE_UINT64);
}

void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& values) {
  WriteNumericDataset(parent, name, values, H5T_STD_U8LE, H5T_NATIVE_UINT8);
}

std::vector<std::uint8_t> ReadBytes(hid_t parent, const std::string& name) {
  return ReadNumericDataset<std::uint8_t>(parent, name, H5T_NATIVE_UINT8);
}

void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::string>& values) {
  Hid type = StringType();
  Hid space = VectorSpace(values.size(), false);
  Hid dataset(Check(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset '" + name + "'"),
              H5Dclose);
  if (values.empty()) return;
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& value : values) pointers.push_back(value.c_str());
  Check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
        "write dataset '" + name + "'");
}

void WriteScalarString(hid_t parent, const std::string& name, const std::string& value) {
  Hid type = StringType();
  Hid space = ScalarSpace();
  Hid dataset(Check(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT),
                    "create dataset '" + name + "'"),
              H5Dclose);
  const char* pointer = value.c_str();
  Check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &pointer),
        "write dataset '" + name + "'");
}

std::vector<double> ReadDoubles(hid_t parent, const std::string& name) {
  return ReadNumericDataset<double>(parent, name, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> ReadInt64s(hid_t parent, const std::string& name) {
  return ReadNumericDataset<std::int64_t>(parent, name, H5T_NATIVE_INT64);
}

std::vector<std::uint64_t> ReadUint64s(hid_t parent, const std::string& name) {
  return ReadNumericDataset<std::uint64_t>(parent, name, H5T_NATIVE_UINT64);
}

std::vector<std::string> ReadStrings(hid_t parent, const std::string& name) {
  Hid dataset = OpenDataset(parent, name);
  Hid type(Check(H5Dget_type(dataset.get()), "type of '" + name + "'"), H5Tclose);
  Hid space(Check(H5Dget_space(dataset.get()), "dataspace of '" + name + "'"), H5Sclose);
  const hid_t id = dataset.get();
  return ReadStringValues(
      type.get(), space.get(), ElementCount(space.get(), name), name,
      [id](hid_t memory, void* buffer) {
        return static_cast<hid_t>(H5Dread(id, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer));
      });
}

std::string ReadScalarString(hid_t parent, const std::string& name) {
  std::vector<std::string> values = ReadStrings(parent, name);
  if (values.size() != 1) throw StoreError("dataset '" + name + "' is not a single string");
  return values.front();
}

Hid WriteTwoColumns(hid_t parent, const std::string& name, const std::vector<double>& x,
                    const std::vector<double>& y) {
  const std::size_t rows = x.size();
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), 2};
  Hid space(Check(H5Screate_simple(2, dims, nullptr), "dataspace"), H5Sclose);
  Hid properties(Check(H5Pcreate(H5P_DATASET_CREATE), "dataset properties"), H5Pclose);
  // Chunking and compression pay only for long series: below a few thousand values the chunk
  // index costs more than deflate saves, and small series stay contiguous.
  constexpr std::size_t kCompressFromRows = 1024;
  constexpr std::size_t kChunkRows = 4096;
  if (rows >= kCompressFromRows && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const hsize_t chunk[2] = {static_cast<hsize_t>(std::min(rows, kChunkRows)), 2};
    Check(H5Pset_chunk(properties.get(), 2, chunk), "chunk size of '" + name + "'");
    Check(H5Pset_shuffle(properties.get()), "shuffle filter of '" + name + "'");
    Check(H5Pset_deflate(properties.get(), 4), "deflate filter of '" + name + "'");
  }
  Hid dataset(Check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                               properties.get(), H5P_DEFAULT),
                    "create dataset '" + name + "'"),
              H5Dclose);
  if (rows > 0) {
    std::vector<double> interleaved(2 * rows);
    for (std::size_t i = 0; i < rows; ++i) {
      interleaved[2 * i] = x[i];
      interleaved[2 * i + 1] = y[i];
    }
    Check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                   interleaved.data()),
          "write dataset '" + name + "'");
  }
  return dataset;
}

void ReadTwoColumns(hid_t dataset, std::vector<double>& x, std::vector<double>& y) {
  Hid space(Check(H5Dget_space(dataset), "dataspace of a series"), H5Sclose);
  const int rank = Check(H5Sget_simple_extent_ndims(space.get()), "rank of a series");
  hsize_t dims[2] = {0, 0};
  if (rank != 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 || dims[1] != 2) {
    throw StoreError("a time series is not an (n, 2) dataset");
  }
  std::vector<double> interleaved(2 * dims[0]);
  if (dims[0] > 0) {
    Check(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, interleaved.data()),
          "read a series");
  }
  x.resize(dims[0]);
  y.resize(dims[0]);
  for (std::size_t i = 0; i < dims[0]; ++i) {
    x[i] = interleaved[2 * i];
    y[i] = interleaved[2 * i + 1];
  }
}

}  // namespace interlock
