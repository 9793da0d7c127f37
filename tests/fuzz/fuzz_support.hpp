#pragma once
// What the fuzz targets share: bad input may be refused (InputError, ConfigError; for a device's reply, the
// DeviceError that names it, e.g. a LensError bad_reply) and nothing else may happen — any other exception escapes
// LLVMFuzzerTestOneInput, aborts, and libFuzzer keeps the input as a crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "config/config_error.hpp"
#include "dds/topic_traits.hpp"

namespace focusdepth::fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `f`; a refusal (InputError, which ConfigError is, or a DeviceError: a lens reply is the device's input) is
// the expected answer to bad input.
template <class F>
void refuse_or_accept(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const DeviceError&) {
  }
}

// For loaders that take a path: a private folder (one per process, removed at exit) holding the input as `name`.
class InputFile {
 public:
  explicit InputFile(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() / ("focusdepth-fuzz-" + std::to_string(::getpid()))),
        path_((dir_ / name).string()) {
    std::filesystem::create_directories(dir_);
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream(path_, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                   static_cast<std::streamsize>(size));
    return path_;
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

// CDR bytes → a sample, exactly as the reader's TopicDataType (topic_traits.hpp) does it on a received payload.
// False: DDS drops the payload (it does not deserialize), so the service never sees it.
template <class Sample>
bool deserialize_sample(const std::uint8_t* data, std::size_t size, Sample& sample) {
  using PubSubType = typename TopicTraits<Sample>::PubSubType;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  PubSubType type;
  return type.deserialize(&payload, &sample);
}

// Records for the stateful targets: [kind byte][u16 LE length][length bytes]..., so one input is a sequence of
// samples. Returns false at the end (or on a truncated record).
struct Record {
  std::uint8_t kind = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};
class Records {
 public:
  Records(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool next(Record& r) {
    if (size_ - at_ < 3) return false;
    r.kind = data_[at_];
    const std::size_t n = data_[at_ + 1] | (static_cast<std::size_t>(data_[at_ + 2]) << 8);
    at_ += 3;
    r.size = std::min(n, size_ - at_);
    r.data = data_ + at_;
    at_ += r.size;
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

}  // namespace focusdepth::fuzz
