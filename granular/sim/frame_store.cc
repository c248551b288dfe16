#include "granular/sim/frame_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "granular/common/status_macros.h"

namespace granular {

struct FrameStore::Spool {
  std::string path;
  int fd = -1;
  std::vector<uint64_t> offsets;  // frame i's bytes are [offsets[i], offsets[i + 1])
  ~Spool() {
    if (fd >= 0) close(fd);
  }
  uint64_t end() const { return offsets.back(); }
};

namespace {

absl::Status Errno(const std::string& what, const std::string& path) {
  return absl::InternalError(absl::StrCat("frame spool '", path, "': ", what, ": ",
                                          std::strerror(errno)));
}

absl::Status WriteAll(int fd, const char* data, uint64_t size, uint64_t offset,
                      const std::string& path) {
  while (size > 0) {
    const ssize_t written = pwrite(fd, data, size, static_cast<off_t>(offset));
    if (written < 0) {
      if (errno == EINTR) continue;
      return Errno("write failed", path);
    }
    data += written;
    size -= written;
    offset += written;
  }
  return absl::OkStatus();
}

absl::Status ReadAll(int fd, char* data, uint64_t size, uint64_t offset, const std::string& path) {
  while (size > 0) {
    const ssize_t got = pread(fd, data, size, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return Errno("read failed", path);
    if (got == 0) return absl::DataLossError(absl::StrCat("frame spool '", path, "' is truncated"));
    data += got;
    size -= got;
    offset += got;
  }
  return absl::OkStatus();
}

}  // namespace

FrameStore::FrameStore() = default;
FrameStore::FrameStore(FrameStore&&) noexcept = default;
FrameStore& FrameStore::operator=(FrameStore&&) noexcept = default;
FrameStore::~FrameStore() = default;

absl::StatusOr<FrameStore> FrameStore::CreateSpool(const std::string& path, bool anonymous) {
  FrameStore store;
  store.spool_ = std::make_unique<Spool>();
  store.spool_->path = path;
  store.spool_->offsets = {0};
  store.spool_->fd = open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (store.spool_->fd < 0) return Errno("cannot create", path);
  if (anonymous && unlink(path.c_str()) != 0) return Errno("cannot unlink", path);
  return store;
}

absl::StatusOr<FrameStore> FrameStore::ResumeSpool(ByteReader& checkpoint,
                                                   const std::string& path) {
  FrameStore store;
  std::vector<uint64_t> offsets;
  if (!checkpoint.GetVector(store.stamps_) || !checkpoint.GetVector(offsets) ||
      offsets.size() != store.stamps_.size() + 1 || offsets.front() != 0) {
    return absl::DataLossError("the checkpoint's frame record is corrupt");
  }
  store.spool_ = std::make_unique<Spool>();
  store.spool_->path = path;
  store.spool_->offsets = std::move(offsets);
  store.spool_->fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (store.spool_->fd < 0) {
    return absl::DataLossError(absl::StrCat("frame spool '", path, "', which the checkpoint's ",
                                            store.stamps_.size(), " frames are in, cannot be "
                                            "opened: ", std::strerror(errno)));
  }
  struct stat info;
  if (fstat(store.spool_->fd, &info) != 0) return Errno("cannot stat", path);
  const uint64_t end = store.spool_->end();
  if (static_cast<uint64_t>(info.st_size) < end) {
    return absl::DataLossError(absl::StrCat("frame spool '", path, "' holds ", info.st_size,
                                            " bytes; the checkpoint's ", store.stamps_.size(),
                                            " frames need ", end));
  }
  // Frames a killed run appended after its checkpoint are written again by this one.
  if (ftruncate(store.spool_->fd, static_cast<off_t>(end)) != 0) {
    return Errno("cannot cut back", path);
  }
  return store;
}

FrameStore FrameStore::FromLoader(std::vector<FrameStamp> stamps, Loader loader) {
  FrameStore store;
  store.stamps_ = std::move(stamps);
  store.loader_ = std::move(loader);
  return store;
}

std::string FrameStore::where() const {
  if (spool_ != nullptr) return spool_->path;
  return loader_ ? "loader" : "memory";
}

absl::Status FrameStore::Append(Snapshot frame) {
  if (loader_) return absl::FailedPreconditionError("a loaded run's frames cannot be appended to");
  const FrameStamp stamp{frame.step, frame.time};
  if (spool_ != nullptr) {
    ByteWriter bytes;
    PutSnapshot(frame, bytes);
    const uint64_t end = spool_->end();
    RETURN_IF_ERROR(WriteAll(spool_->fd, bytes.bytes().data(), bytes.bytes().size(), end,
                             spool_->path));
    spool_->offsets.push_back(end + bytes.bytes().size());
  } else {
    in_memory_.push_back(std::move(frame));
  }
  stamps_.push_back(stamp);
  return absl::OkStatus();
}

absl::StatusOr<Snapshot> FrameStore::Read(int64_t index) const {
  if (index < 0 || index >= size()) {
    return absl::OutOfRangeError(
        absl::StrCat("frame ", index, " does not exist (", size(), " frames in ", where(), ")"));
  }
  if (loader_) return loader_(index);
  if (spool_ == nullptr) return in_memory_[index];
  const uint64_t begin = spool_->offsets[index];
  std::vector<char> bytes(spool_->offsets[index + 1] - begin);
  RETURN_IF_ERROR(ReadAll(spool_->fd, bytes.data(), bytes.size(), begin, spool_->path));
  ByteReader in(bytes);
  Snapshot frame;
  if (!GetSnapshot(in, frame) || !in.at_end() || frame.step != stamps_[index].step) {
    return absl::DataLossError(
        absl::StrCat("frame spool '", spool_->path, "': frame ", index, " is corrupt"));
  }
  return frame;
}

absl::StatusOr<Snapshot> FrameStore::ReadLast() const {
  if (empty()) return absl::FailedPreconditionError(absl::StrCat("no frames in ", where()));
  return Read(size() - 1);
}

absl::Status FrameStore::ForEachFrom(int64_t first, const Visitor& visit) const {
  for (int64_t i = std::max<int64_t>(first, 0); i < size(); ++i) {
    if (spool_ == nullptr && !loader_) {
      RETURN_IF_ERROR(visit(in_memory_[i]));
      continue;
    }
    ASSIGN_OR_RETURN(const Snapshot frame, Read(i));
    RETURN_IF_ERROR(visit(frame));
  }
  return absl::OkStatus();
}

int64_t FrameStore::FirstAtOrAfter(double time_s) const {
  int64_t i = 0;
  while (i < size() && stamps_[i].time < time_s) ++i;
  return i;
}

absl::Status FrameStore::PutCheckpoint(ByteWriter& out) const {
  if (spool_ == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat("frames in ", where(), " cannot be checkpointed; spool them"));
  }
  if (fdatasync(spool_->fd) != 0) return Errno("cannot sync", spool_->path);
  out.PutVector(stamps_);
  out.PutVector(spool_->offsets);
  return absl::OkStatus();
}

}  // namespace granular
