#pragma once
// Reads an MCAP file (the layout mcap_writer.hpp writes, and any other writer's with uncompressed chunks): every
// record of the data section in file order, chunks opened, CRCs checked. Enough for replay, which needs the
// messages of some topics in order; not a seeking reader (summary and indexes are skipped).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace focusdepth {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
};

class McapReader {
 public:
  // Reads `path` whole. Throws InputError naming the file and the byte offset of what is wrong (no MCAP magic, a
  // record running past the end, a CRC mismatch, a compressed chunk, a message of an unknown channel).
  explicit McapReader(const std::string& path);

  // Every message in file order (the order it was recorded in), with its channel.
  void for_each_message(const std::function<void(const McapChannel&, const McapMessage&)>& on_message) const;

  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }

 private:
  struct Cursor;
  void scan(Cursor& c, bool in_chunk, std::vector<McapMessage>* messages);

  std::string path_, bytes_, profile_, library_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<McapMessage> messages_;
};

}  // namespace focusdepth
