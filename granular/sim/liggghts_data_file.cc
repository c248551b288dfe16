#include "granular/sim/liggghts_data_file.h"

#include <fstream>
#include <sstream>
#include <unordered_map>

#include "absl/strings/str_cat.h"

namespace granular {

absl::StatusOr<DataFile> ReadLiggghtsDataFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open data file '", path, "'"));
  DataFile data;
  int64_t declared_atoms = -1;
  std::string line;
  int line_number = 0;
  bool in_atoms = false;
  bool in_velocities = false;
  std::unordered_map<int64_t, size_t> index_of_id;
  while (std::getline(file, line)) {
    ++line_number;
    const size_t comment = line.find('#');
    if (comment != std::string::npos) line.resize(comment);
    std::istringstream fields(line);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!in_atoms) {
      double low, high;
      std::string a, b;
      if (line.find(" atoms") != std::string::npos) {
        fields >> declared_atoms;
      } else if (line.find("xlo xhi") != std::string::npos) {
        fields >> low >> high;
        data.box_min.x() = low;
        data.box_max.x() = high;
      } else if (line.find("ylo yhi") != std::string::npos) {
        fields >> low >> high;
        data.box_min.y() = low;
        data.box_max.y() = high;
      } else if (line.find("zlo zhi") != std::string::npos) {
        fields >> low >> high;
        data.box_min.z() = low;
        data.box_max.z() = high;
      } else if (line.rfind("Atoms", 0) == 0) {
        in_atoms = true;
      }
      continue;
    }
    if (line.rfind("Velocities", 0) == 0) {
      in_velocities = true;
      continue;
    }
    if (in_velocities) {
      int64_t id;
      Eigen::Vector3d v, w;
      if (!(fields >> id >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z())) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ":", line_number, ": expected 'id vx vy vz wx wy wz', got '", line, "'"));
      }
      const auto it = index_of_id.find(id);
      if (it == index_of_id.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", line_number, ": velocity for unknown atom id ", id));
      }
      data.atoms[it->second].velocity = v;
      data.atoms[it->second].angular_velocity = w;
      continue;
    }
    DataFileAtom atom;
    if (!(fields >> atom.id >> atom.type >> atom.diameter >> atom.density >> atom.position.x() >>
          atom.position.y() >> atom.position.z())) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ":", line_number, ": expected 'id type diameter density x y z', got '", line, "'"));
    }
    if (atom.diameter <= 0.0 || atom.density <= 0.0) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", line_number,
                                                     ": diameter and density must be > 0"));
    }
    index_of_id[atom.id] = data.atoms.size();
    data.atoms.push_back(atom);
  }
  if (declared_atoms >= 0 && declared_atoms != static_cast<int64_t>(data.atoms.size())) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": header declares ", declared_atoms,
                                                   " atoms, file lists ", data.atoms.size()));
  }
  return data;
}

}  // namespace granular
