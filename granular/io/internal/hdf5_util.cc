#include "granular/io/internal/hdf5_util.h"

#include <cstdint>
#include <string>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace granular::io_internal {
namespace {

const char* TypeClassName(H5T_class_t type_class) {
  switch (type_class) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "float";
    case H5T_STRING:
      return "string";
    default:
      return "other";
  }
}

// Throws like the C++ API does when a C call it wraps fails.
void ThrowIfNegative(herr_t rc, const char* function) {
  if (rc < 0) throw H5::PropListIException(function, "HDF5 C call failed");
}

H5::StrType FixedStringType(const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, value.empty() ? 1 : value.size());
  type.setStrpad(H5T_STR_NULLPAD);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

}  // namespace

void SilenceHdf5ErrorPrinting() {
  static const bool silenced = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)silenced;
}

absl::Status Hdf5Error(const H5::Exception& e, absl::string_view what) {
  return absl::InternalError(
      absl::StrCat(what, ": HDF5 ", e.getFuncName(), ": ", e.getDetailMsg()));
}

// ---------------------------------------------------------------------------------------------
// Writing.

H5::FileCreatPropList DeterministicFileCreation() {
  H5::FileCreatPropList fcpl;
  // A file creation list is also a group creation list (for the root group). The root group
  // in the earliest format carries no timestamp today; this keeps it so if that changes.
  ThrowIfNegative(H5Pset_obj_track_times(fcpl.getId(), false), "H5Pset_obj_track_times");
  return fcpl;
}

H5::FileAccPropList DeterministicFileAccess() {
  H5::FileAccPropList fapl;
  fapl.setLibverBounds(H5F_LIBVER_EARLIEST, H5F_LIBVER_V18);
  return fapl;
}

H5::DSetCreatPropList UntimedDatasetCreation() {
  H5::DSetCreatPropList dcpl;
  ThrowIfNegative(H5Pset_obj_track_times(dcpl.getId(), false), "H5Pset_obj_track_times");
  return dcpl;
}

H5::Group CreateUntimedGroup(const H5::Group& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl < 0) throw H5::PropListIException("H5Pcreate", "cannot create a gcpl");
  if (H5Pset_obj_track_times(gcpl, false) < 0) {
    H5Pclose(gcpl);
    throw H5::PropListIException("H5Pset_obj_track_times", "cannot disable timestamps");
  }
  const hid_t group_id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (group_id < 0) {
    throw H5::GroupIException("H5Gcreate2", absl::StrCat("cannot create group ", name));
  }
  // H5::Group(hid_t) takes its own reference to the id; drop ours.
  H5::Group group(group_id);
  H5Gclose(group_id);
  return group;
}

void WriteDatasetRaw(const H5::Group& parent, const std::string& name, const void* data,
                     const H5::PredType& memory_type, const H5::PredType& file_type, hsize_t rows,
                     hsize_t columns) {
  const hsize_t dims[2] = {rows, columns};
  const H5::DataSpace space(columns == 0 ? 1 : 2, dims);
  H5::DataSet dataset = parent.createDataSet(name, file_type, space, UntimedDatasetCreation());
  // Zero rows: nothing to store (a contiguous dataset allocates no space until written).
  if (rows > 0) dataset.write(data, memory_type);
}

void WriteStringAttribute(const H5::H5Object& object, const std::string& name,
                          const std::string& value) {
  const H5::StrType type = FixedStringType(value);
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  // c_str() holds max(1, size) bytes: the value, or one NUL for the empty string.
  attribute.write(type, value.c_str());
}

void WriteStringDataset(const H5::Group& parent, const std::string& name,
                        const std::string& value) {
  const H5::StrType type = FixedStringType(value);
  H5::DataSet dataset =
      parent.createDataSet(name, type, H5::DataSpace(H5S_SCALAR), UntimedDatasetCreation());
  dataset.write(value.c_str(), type);
}

// ---------------------------------------------------------------------------------------------
// Reading.

bool PathExists(const H5::H5File& file, const std::string& path) {
  std::string prefix;
  for (absl::string_view part : absl::StrSplit(path, '/', absl::SkipEmpty())) {
    absl::StrAppend(&prefix, "/", part);
    const htri_t exists = H5Lexists(file.getId(), prefix.c_str(), H5P_DEFAULT);
    if (exists <= 0) return false;
  }
  return true;
}

absl::StatusOr<H5::Group> OpenGroup(const H5::H5File& file, const std::string& path) {
  if (!PathExists(file, path)) {
    return absl::NotFoundError(absl::StrCat(file.getFileName(), ": missing group ", path));
  }
  try {
    return file.openGroup(path);
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat(file.getFileName(), ": opening group ", path));
  }
}

absl::StatusOr<std::vector<std::string>> ListGroup(const H5::H5File& file,
                                                   const std::string& path) {
  absl::StatusOr<H5::Group> group = OpenGroup(file, path);
  if (!group.ok()) return group.status();
  try {
    std::vector<std::string> names;
    const hsize_t count = group->getNumObjs();
    names.reserve(count);
    for (hsize_t i = 0; i < count; ++i) names.push_back(group->getObjnameByIdx(i));
    return names;
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat(file.getFileName(), ": listing group ", path));
  }
}

absl::StatusOr<H5::DataSet> OpenDataset(const H5::H5File& file, const std::string& path,
                                        H5T_class_t type_class, hsize_t columns, hsize_t* rows) {
  const std::string where = absl::StrCat(file.getFileName(), ": dataset ", path);
  if (!PathExists(file, path)) {
    return absl::NotFoundError(absl::StrCat(file.getFileName(), ": missing dataset ", path));
  }
  try {
    H5::DataSet dataset = file.openDataSet(path);
    const H5T_class_t found_class = dataset.getTypeClass();
    if (found_class != type_class) {
      return absl::DataLossError(absl::StrCat(where, " has type class ", TypeClassName(found_class),
                                              ", expected ", TypeClassName(type_class)));
    }
    const H5::DataSpace space = dataset.getSpace();
    const int rank = space.getSimpleExtentNdims();
    hsize_t dims[2] = {0, 0};
    if (rank == 0 && columns == 0) {
      *rows = 1;  // scalar
    } else if (rank == 1 && columns == 0) {
      space.getSimpleExtentDims(dims);
      *rows = dims[0];
    } else if (rank == 2 && columns > 0) {
      space.getSimpleExtentDims(dims);
      if (dims[1] != columns) {
        return absl::DataLossError(
            absl::StrCat(where, " has ", dims[1], " columns, expected ", columns));
      }
      *rows = dims[0];
    } else {
      return absl::DataLossError(
          absl::StrCat(where, " has rank ", rank, ", expected ", columns == 0 ? 1 : 2));
    }
    return dataset;
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat("opening ", where));
  }
}

absl::Status ReadAttributeRaw(const H5::H5File& file, const std::string& object_path,
                              const std::string& name, const H5::PredType& memory_type,
                              H5T_class_t type_class, hsize_t count, void* out) {
  const std::string where =
      absl::StrCat(file.getFileName(), ": attribute '", name, "' of ", object_path);
  if (!PathExists(file, object_path)) {
    return absl::NotFoundError(absl::StrCat(file.getFileName(), ": missing group ", object_path));
  }
  try {
    const H5::Group group = file.openGroup(object_path);
    if (!group.attrExists(name)) return absl::NotFoundError(absl::StrCat(where, " is missing"));
    const H5::Attribute attribute = group.openAttribute(name);
    const H5T_class_t found_class = attribute.getTypeClass();
    if (found_class != type_class) {
      return absl::DataLossError(absl::StrCat(where, " has type class ", TypeClassName(found_class),
                                              ", expected ", TypeClassName(type_class)));
    }
    const hssize_t points = attribute.getSpace().getSimpleExtentNpoints();
    const hssize_t wanted = count == 0 ? 1 : static_cast<hssize_t>(count);
    if (points != wanted) {
      return absl::DataLossError(
          absl::StrCat(where, " has ", points, " values, expected ", wanted));
    }
    attribute.read(memory_type, out);
    return absl::OkStatus();
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat("reading ", where));
  }
}

absl::StatusOr<std::string> ReadStringAttribute(const H5::H5File& file,
                                                const std::string& object_path,
                                                const std::string& name) {
  const std::string where =
      absl::StrCat(file.getFileName(), ": attribute '", name, "' of ", object_path);
  if (!PathExists(file, object_path)) {
    return absl::NotFoundError(absl::StrCat(file.getFileName(), ": missing group ", object_path));
  }
  try {
    const H5::Group group = file.openGroup(object_path);
    if (!group.attrExists(name)) return absl::NotFoundError(absl::StrCat(where, " is missing"));
    const H5::Attribute attribute = group.openAttribute(name);
    if (attribute.getTypeClass() != H5T_STRING) {
      return absl::DataLossError(absl::StrCat(where, " is not a string"));
    }
    std::string value;
    attribute.read(attribute.getStrType(), value);
    return value;
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat("reading ", where));
  }
}

absl::StatusOr<std::string> ReadStringDataset(const H5::H5File& file, const std::string& path) {
  hsize_t rows = 0;
  absl::StatusOr<H5::DataSet> dataset = OpenDataset(file, path, H5T_STRING, 0, &rows);
  if (!dataset.ok()) return dataset.status();
  if (dataset->getSpace().getSimpleExtentNdims() != 0) {
    return absl::DataLossError(
        absl::StrCat(file.getFileName(), ": dataset ", path, " is not a scalar string"));
  }
  try {
    std::string value;
    dataset->read(value, dataset->getStrType());
    return value;
  } catch (const H5::Exception& e) {
    return Hdf5Error(e, absl::StrCat(file.getFileName(), ": reading dataset ", path));
  }
}

}  // namespace granular::io_internal
