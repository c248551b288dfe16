#include "granular/io/directories.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace granular {

absl::Status MakeDirectories(const std::string& path) {
  std::string partial = (!path.empty() && path[0] == '/') ? "/" : "";
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0755) == 0) continue;
    struct stat info;
    // EEXIST also covers a plain file of that name, which is no folder to write into.
    if (errno == EEXIST && stat(partial.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) continue;
    return absl::UnavailableError(
        absl::StrCat("cannot create directory '", partial, "': ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

}  // namespace granular
