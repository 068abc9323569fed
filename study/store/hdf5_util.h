// Thin RAII and typed helpers over the HDF5 C API for the store's writer and reader.
//
// Every call's return code is checked; a failure throws StoreError with what was being done
// and HDF5's own innermost error text (the caller adds the file's path). HDF5's automatic
// error printing is switched off for the duration of a store operation (Hdf5Quiet) and
// restored afterwards, so the store prints nothing and leaves the library as it found it.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace interlock {

// Switches HDF5's automatic error printing off for its lifetime, restoring the previous
// handler (this thread's error stack; the store is used from one thread).
class Hdf5Quiet {
 public:
  Hdf5Quiet();
  ~Hdf5Quiet();
  Hdf5Quiet(const Hdf5Quiet&) = delete;
  Hdf5Quiet& operator=(const Hdf5Quiet&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
  bool restore_ = false;
};

// Switches HDF5's automatic error printing off for the whole process (all threads' default
// stacks): `interlock` calls it first thing, so that no code path can print a raw HDF5 error
// stack; failures are translated into StoreError messages instead.
void DisableHdf5ErrorPrinting();

// An owned HDF5 identifier closed with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Hid& operator=(Hid&& other) noexcept;
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { Reset(); }
  hid_t get() const { return id_; }
  // Closes now and reports failure (closing a file flushes it: that is where a full disk shows).
  void Close(const std::string& what);

 private:
  void Reset();
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Throws StoreError("WHAT: <HDF5's message>") if `status` < 0; returns it otherwise.
hid_t Check(hid_t status, const std::string& what);

// Owned wrappers that throw on failure.
Hid CreateGroup(hid_t parent, const std::string& name, bool track_order = false);
Hid OpenGroup(hid_t parent, const std::string& name);
bool LinkExists(hid_t parent, const std::string& name);

// Attributes (scalars are scalar dataspaces; strings are variable-length UTF-8).
void WriteAttribute(hid_t object, const std::string& name, const std::string& value);
void WriteAttribute(hid_t object, const std::string& name, std::int64_t value);
void WriteAttribute(hid_t object, const std::string& name, std::uint64_t value);
void WriteAttribute(hid_t object, const std::string& name, double value);
void WriteAttribute(hid_t object, const std::string& name,
                    const std::vector<std::uint64_t>& values);
bool AttributeExists(hid_t object, const std::string& name);
std::string ReadStringAttribute(hid_t object, const std::string& name);
std::int64_t ReadInt64Attribute(hid_t object, const std::string& name);
std::uint64_t ReadUint64Attribute(hid_t object, const std::string& name);
double ReadDoubleAttribute(hid_t object, const std::string& name);
std::vector<std::uint64_t> ReadUint64ArrayAttribute(hid_t object, const std::string& name);
// Names of an object's attributes, in name order.
std::vector<std::string> AttributeNames(hid_t object);

// One-dimensional datasets (and the scalar string dataset /config).
void WriteDataset(hid_t parent, const std::string& name, const std::vector<double>& values);
void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values);
void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::uint64_t>& values);
void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::string>& values);
void WriteDataset(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& values);
void WriteScalarString(hid_t parent, const std::string& name, const std::string& value);
std::vector<double> ReadDoubles(hid_t parent, const std::string& name);
std::vector<std::int64_t> ReadInt64s(hid_t parent, const std::string& name);
std::vector<std::uint64_t> ReadUint64s(hid_t parent, const std::string& name);
std::vector<std::string> ReadStrings(hid_t parent, const std::string& name);
std::vector<std::uint8_t> ReadBytes(hid_t parent, const std::string& name);
std::string ReadScalarString(hid_t parent, const std::string& name);

// An (n, 2) dataset of doubles, columns x and y; chunked and deflate-compressed when large.
Hid WriteTwoColumns(hid_t parent, const std::string& name, const std::vector<double>& x,
                    const std::vector<double>& y);
void ReadTwoColumns(hid_t dataset, std::vector<double>& x, std::vector<double>& y);

}  // namespace interlock
