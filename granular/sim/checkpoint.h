// checkpoint.h -- binary checkpoints from which a run continues bit-for-bit.
//
// A checkpoint holds the engine state (SystemState) and the runner's own state (stage, output
// records so far) as an opaque byte payload. Files are written to `<path>.tmp` and renamed, so
// a crash leaves the previous checkpoint intact. The format is private to one build of the
// project: a magic string and a format version guard against reading anything else.
#ifndef GRANULAR_SIM_CHECKPOINT_H_
#define GRANULAR_SIM_CHECKPOINT_H_

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"
#include "granular/sim/dem_system.h"

namespace granular {

// Appends/reads plain values and arrays of plain values to/from a byte buffer.
class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    const char* bytes = reinterpret_cast<const char*>(&value);
    buffer_.insert(buffer_.end(), bytes, bytes + sizeof(T));
  }
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    Put<uint64_t>(values.size());
    const char* bytes = reinterpret_cast<const char*>(values.data());
    buffer_.insert(buffer_.end(), bytes, bytes + sizeof(T) * values.size());
  }
  void PutString(const std::string& text) {
    Put<uint64_t>(text.size());
    buffer_.insert(buffer_.end(), text.begin(), text.end());
  }
  const std::vector<char>& bytes() const { return buffer_; }

 private:
  std::vector<char> buffer_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& value) {
    if (offset_ + sizeof(T) > bytes_.size()) return false;
    std::copy(bytes_.data() + offset_, bytes_.data() + offset_ + sizeof(T),
              reinterpret_cast<char*>(&value));
    offset_ += sizeof(T);
    return true;
  }
  template <typename T>
  bool GetVector(std::vector<T>& values) {
    uint64_t count = 0;
    if (!Get(count) || offset_ + sizeof(T) * count > bytes_.size()) return false;
    values.resize(count);
    std::copy(bytes_.data() + offset_, bytes_.data() + offset_ + sizeof(T) * count,
              reinterpret_cast<char*>(values.data()));
    offset_ += sizeof(T) * count;
    return true;
  }
  bool GetString(std::string& text) {
    uint64_t count = 0;
    if (!Get(count) || offset_ + count > bytes_.size()) return false;
    text.assign(bytes_.data() + offset_, count);
    offset_ += count;
    return true;
  }
  bool at_end() const { return offset_ == bytes_.size(); }

 private:
  const std::vector<char>& bytes_;
  size_t offset_ = 0;
};

void PutSystemState(const SystemState& state, ByteWriter& out);
bool GetSystemState(ByteReader& in, SystemState& state);
void PutSnapshot(const Snapshot& snapshot, ByteWriter& out);
bool GetSnapshot(ByteReader& in, Snapshot& snapshot);

// Writes `payload` atomically after the config's text, which ties the checkpoint to its config.
absl::Status WriteCheckpointFile(const std::string& path, const std::string& config_text,
                                 const std::vector<char>& payload);

struct CheckpointFile {
  std::string config_text;  // the text WriteCheckpointFile was given
  std::vector<char> payload;
};
// Reads a checkpoint without judging its config: whether a run may continue from it is the
// caller's rule (CheckRestartConfig in restart_config.h).
absl::StatusOr<CheckpointFile> ReadCheckpointFile(const std::string& path);

}  // namespace granular

#endif  // GRANULAR_SIM_CHECKPOINT_H_
