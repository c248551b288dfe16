// hdf5_util.h -- the HDF5 mechanics shared by RunWriter and RunReader.
//
// Internal to granular/io. Two error models meet here: the HDF5 C++ API throws H5::Exception,
// the project returns absl::Status. The Write* helpers throw (RunWriter catches at its public
// methods); the Read* helpers catch and return Status naming the file and the object.
//
// Determinism: every group and dataset is created with object timestamps off, and files use
// fixed library-version bounds, so the same data written twice gives byte-identical files.
#ifndef GRANULAR_IO_INTERNAL_HDF5_UTIL_H_
#define GRANULAR_IO_INTERNAL_HDF5_UTIL_H_

#include <cstdint>
#include <string>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace granular::io_internal {

// Maps a C++ element type to its in-memory HDF5 type, the little-endian type stored in files
// (files read the same on any host) and the HDF5 type class a reader accepts.
template <typename T>
struct Hdf5Type;

template <>
struct Hdf5Type<double> {
  static const H5::PredType& Memory() { return H5::PredType::NATIVE_DOUBLE; }
  static const H5::PredType& File() { return H5::PredType::IEEE_F64LE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct Hdf5Type<int64_t> {
  static const H5::PredType& Memory() { return H5::PredType::NATIVE_INT64; }
  static const H5::PredType& File() { return H5::PredType::STD_I64LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<uint64_t> {
  static const H5::PredType& Memory() { return H5::PredType::NATIVE_UINT64; }
  static const H5::PredType& File() { return H5::PredType::STD_U64LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<int32_t> {
  static const H5::PredType& Memory() { return H5::PredType::NATIVE_INT32; }
  static const H5::PredType& File() { return H5::PredType::STD_I32LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<uint8_t> {
  static const H5::PredType& Memory() { return H5::PredType::NATIVE_UINT8; }
  static const H5::PredType& File() { return H5::PredType::STD_U8LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

// Turns off HDF5's printing of its error stack to stderr (errors come back as Status instead).
// Process-wide and idempotent; RunWriter::Create and RunReader::Open call it.
void SilenceHdf5ErrorPrinting();

// A Status for an HDF5 exception: InternalError("<what>: <HDF5 function>: <HDF5 message>").
absl::Status Hdf5Error(const H5::Exception& e, absl::string_view what);

// ---------------------------------------------------------------------------------------------
// Writing. These throw H5::Exception on failure.

// File creation / access properties for deterministic files: no root-group timestamps and
// library-version bounds pinned to [earliest, v1.8], so neither the library's defaults nor a
// newer library change the bytes written.
H5::FileCreatPropList DeterministicFileCreation();
H5::FileAccPropList DeterministicFileAccess();

// Dataset creation properties with object timestamps off. Contiguous layout unless the caller
// adds chunking.
H5::DSetCreatPropList UntimedDatasetCreation();

// Creates group `name` in `parent` with object timestamps off (the C++ API's createGroup()
// takes no group creation property list, so this goes through H5Gcreate2).
H5::Group CreateUntimedGroup(const H5::Group& parent, const std::string& name);

// Writes a contiguous dataset of `rows` values (`columns` == 0) or `rows` x `columns` values
// (row-major) from `data`. `data` may be null when rows == 0.
void WriteDatasetRaw(const H5::Group& parent, const std::string& name, const void* data,
                     const H5::PredType& memory_type, const H5::PredType& file_type, hsize_t rows,
                     hsize_t columns);

template <typename T>
void WriteDataset(const H5::Group& parent, const std::string& name, const std::vector<T>& data,
                  hsize_t columns = 0) {
  const hsize_t rows = columns == 0 ? data.size() : data.size() / columns;
  WriteDatasetRaw(parent, name, data.empty() ? nullptr : data.data(), Hdf5Type<T>::Memory(),
                  Hdf5Type<T>::File(), rows, columns);
}

// A scalar dataset holding one value.
template <typename T>
void WriteScalarDataset(const H5::Group& parent, const std::string& name, T value) {
  H5::DataSet dataset = parent.createDataSet(name, Hdf5Type<T>::File(), H5::DataSpace(H5S_SCALAR),
                                             UntimedDatasetCreation());
  dataset.write(&value, Hdf5Type<T>::Memory());
}

template <typename T>
void WriteScalarAttribute(const H5::H5Object& object, const std::string& name, T value) {
  H5::Attribute attribute =
      object.createAttribute(name, Hdf5Type<T>::File(), H5::DataSpace(H5S_SCALAR));
  attribute.write(Hdf5Type<T>::Memory(), &value);
}

// A 1-D attribute of `values.size()` elements (must be non-empty).
template <typename T>
void WriteArrayAttribute(const H5::H5Object& object, const std::string& name,
                         const std::vector<T>& values) {
  const hsize_t count = values.size();
  H5::Attribute attribute =
      object.createAttribute(name, Hdf5Type<T>::File(), H5::DataSpace(1, &count));
  attribute.write(Hdf5Type<T>::Memory(), values.data());
}

// Strings are fixed-length (max(1, size) bytes), NUL-padded, UTF-8, in a scalar dataspace.
// The empty string is stored as a single NUL byte. Fixed-length strings keep the bytes
// deterministic (no global heap) and read back in h5py as bytes.
void WriteStringAttribute(const H5::H5Object& object, const std::string& name,
                          const std::string& value);
void WriteStringDataset(const H5::Group& parent, const std::string& name, const std::string& value);

// ---------------------------------------------------------------------------------------------
// Reading. These return Status; messages name the file and the object.

// Whether the object at absolute `path` ("/a/b/c") exists; checks each link on the way, so a
// missing parent gives false rather than an HDF5 error.
bool PathExists(const H5::H5File& file, const std::string& path);

// The group at absolute `path`; NotFound if it does not exist.
absl::StatusOr<H5::Group> OpenGroup(const H5::H5File& file, const std::string& path);

// Names of the links in the group at `path`, in HDF5's name order.
absl::StatusOr<std::vector<std::string>> ListGroup(const H5::H5File& file, const std::string& path);

// Opens the dataset at `path`, checks its type class, and returns its rows. `columns` == 0
// wants a 1-D dataset; otherwise a 2-D dataset with exactly `columns` columns. A scalar
// dataset counts as one row when `columns` == 0.
absl::StatusOr<H5::DataSet> OpenDataset(const H5::H5File& file, const std::string& path,
                                        H5T_class_t type_class, hsize_t columns, hsize_t* rows);

// Reads a whole 1-D (`columns` == 0) or rows x `columns` dataset, row-major. When
// `expected_rows` >= 0 the dataset must have exactly that many rows.
template <typename T>
absl::StatusOr<std::vector<T>> ReadDataset(const H5::H5File& file, const std::string& path,
                                           hsize_t columns = 0, int64_t expected_rows = -1) {
  hsize_t rows = 0;
  absl::StatusOr<H5::DataSet> dataset =
      OpenDataset(file, path, Hdf5Type<T>::kClass, columns, &rows);
  if (!dataset.ok()) return dataset.status();
  if (expected_rows >= 0 && rows != static_cast<hsize_t>(expected_rows)) {
    return absl::DataLossError(absl::StrCat(file.getFileName(), ": dataset ", path, " has ", rows,
                                            " rows, expected ", expected_rows));
  }
  std::vector<T> values(rows * (columns == 0 ? 1 : columns));
  if (values.empty()) return values;
  try {
    dataset->read(values.data(), Hdf5Type<T>::Memory());
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat(file.getFileName(), ": reading dataset ", path));
  }
  return values;
}

// Reads `count` values of attribute `name` on the group at `object_path` (count == 0: a
// scalar attribute, one value). All attributes of the layout sit on groups.
absl::Status ReadAttributeRaw(const H5::H5File& file, const std::string& object_path,
                              const std::string& name, const H5::PredType& memory_type,
                              H5T_class_t type_class, hsize_t count, void* out);

template <typename T>
absl::StatusOr<T> ReadScalarAttribute(const H5::H5File& file, const std::string& object_path,
                                      const std::string& name) {
  T value{};
  absl::Status status = ReadAttributeRaw(file, object_path, name, Hdf5Type<T>::Memory(),
                                         Hdf5Type<T>::kClass, 0, &value);
  if (!status.ok()) return status;
  return value;
}

template <typename T>
absl::StatusOr<std::vector<T>> ReadArrayAttribute(const H5::H5File& file,
                                                  const std::string& object_path,
                                                  const std::string& name, hsize_t count) {
  std::vector<T> values(count);
  absl::Status status = ReadAttributeRaw(file, object_path, name, Hdf5Type<T>::Memory(),
                                         Hdf5Type<T>::kClass, count, values.data());
  if (!status.ok()) return status;
  return values;
}

// Strings, fixed- or variable-length; a fixed-length string ends at its first NUL. The
// attribute sits on the group at `object_path`; the dataset is scalar.
absl::StatusOr<std::string> ReadStringAttribute(const H5::H5File& file,
                                                const std::string& object_path,
                                                const std::string& name);
absl::StatusOr<std::string> ReadStringDataset(const H5::H5File& file, const std::string& path);

}  // namespace granular::io_internal

#endif  // GRANULAR_IO_INTERNAL_HDF5_UTIL_H_
