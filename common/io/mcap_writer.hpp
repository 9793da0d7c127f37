#pragma once
// An MCAP file writer (https://mcap.dev/spec, version 0 of the format): the container Foxglove, ros2 bag and the
// MCAP tools open. Messages go into uncompressed chunks, each followed by its message indexes; the summary section
// repeats the schemas and channels and holds the statistics and chunk indexes, with summary offsets to each group,
// so a reader can seek without scanning. Pure C++: the bytes of a message are the caller's (e.g. DDS CDR samples).
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace focusdepth {

// CRC-32 as zlib and MCAP define it (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF). `crc` is a previous
// result to continue from (0 to start).
std::uint32_t crc32_ieee(const void* data, std::size_t size, std::uint32_t crc = 0);

struct McapWriterOptions {
  std::string profile;                 // the Header's profile ("" : none, "ros2" for ROS 2 bags)
  std::string library = "focusdepth";  // the Header's library
  std::size_t chunk_size = 1 << 20;    // a chunk is closed once its records reach this many bytes
};

class McapWriter {
 public:
  // Writes the magic and the Header to `out` at once. `out` must outlive the writer.
  McapWriter(std::ostream& out, McapWriterOptions options = {});
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids are given out from 1 (schema id 0 means "no schema" in MCAP) and 0 for channels.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  // Times in nanoseconds (MCAP leaves the epoch to the file; ours is the Unix epoch).
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, const void* data, std::size_t size);

  // Closes the last chunk and writes DataEnd, the summary, the Footer and the closing magic. Throws InputError
  // when `out` failed at any point. Nothing can be written afterwards.
  void finish();

  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t message_count(std::uint16_t channel_id) const;

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void write_out(const std::string& bytes, bool data_section);
  void flush_chunk();
  void check_open(const char* what) const;

  std::ostream& out_;
  McapWriterOptions options_;
  std::uint64_t position_ = 0;  // bytes written to out_
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schemas_, channels_;  // their records, for the summary
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  // The open chunk: its records and, per channel, (log_time, offset within the records) of each message.
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  bool finished_ = false;
};

}  // namespace focusdepth
