#include "io/mcap_reader.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include "config/config_error.hpp"
#include "io/mcap_writer.hpp"

namespace focusdepth {
namespace {
constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;
}  // namespace

// A bounded view of bytes_ with the spec's little-endian primitives; every read is checked against `end`.
struct McapReader::Cursor {
  const std::string& path;
  const std::string& bytes;
  std::size_t at, end;

  [[noreturn]] void bad(const std::string& what) const {
    throw InputError(path + ": byte " + std::to_string(at) + ": " + what);
  }
  void need(std::size_t n) const {
    if (n > end - at) bad("a record runs past its end (truncated or not MCAP)");
  }
  std::uint64_t uint(std::size_t n) {
    need(n);
    std::uint64_t v = 0;
    for (std::size_t i = n; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    at += n;
    return v;
  }
  std::string raw(std::size_t n) {
    need(n);
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  }
  std::string string() { return raw(static_cast<std::size_t>(uint(4))); }
};

McapReader::McapReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes_.size() < 2 * kMagicSize || bytes_.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    throw InputError(path + ": not an MCAP file (no MCAP magic at its start)");
  }
  if (bytes_.compare(bytes_.size() - kMagicSize, kMagicSize, kMagic, kMagicSize) != 0) {
    throw InputError(path + ": no MCAP magic at its end (a recording that did not finish?)");
  }
  Cursor c{path_, bytes_, kMagicSize, bytes_.size() - kMagicSize};
  scan(c, false, &messages_);
}

void McapReader::scan(Cursor& c, bool in_chunk, std::vector<McapMessage>* messages) {
  while (c.at < c.end) {
    const std::size_t record_at = c.at;
    const auto op = static_cast<std::uint8_t>(c.uint(1));
    const std::uint64_t length = c.uint(8);
    c.need(length);
    Cursor r{c.path, c.bytes, c.at, c.at + static_cast<std::size_t>(length)};
    c.at = r.end;
    switch (op) {
      case 0x01:  // Header
        profile_ = r.string();
        library_ = r.string();
        break;
      case 0x03: {  // Schema
        McapSchema s;
        s.id = static_cast<std::uint16_t>(r.uint(2));
        s.name = r.string();
        s.encoding = r.string();
        s.data = r.string();
        schemas_[s.id] = std::move(s);
        break;
      }
      case 0x04: {  // Channel
        McapChannel ch;
        ch.id = static_cast<std::uint16_t>(r.uint(2));
        ch.schema_id = static_cast<std::uint16_t>(r.uint(2));
        ch.topic = r.string();
        ch.message_encoding = r.string();
        const std::uint64_t map_size = r.uint(4);
        r.need(map_size);
        Cursor m{r.path, r.bytes, r.at, r.at + static_cast<std::size_t>(map_size)};
        while (m.at < m.end) {
          std::string k = m.string();
          ch.metadata[k] = m.string();
        }
        channels_[ch.id] = std::move(ch);
        break;
      }
      case 0x05: {  // Message
        McapMessage msg;
        msg.channel_id = static_cast<std::uint16_t>(r.uint(2));
        msg.sequence = static_cast<std::uint32_t>(r.uint(4));
        msg.log_time = r.uint(8);
        msg.publish_time = r.uint(8);
        msg.data = r.raw(r.end - r.at);
        if (!channels_.count(msg.channel_id)) {
          c.at = record_at;
          c.bad("a message of channel " + std::to_string(msg.channel_id) + ", which no Channel record defined before");
        }
        messages->push_back(std::move(msg));
        break;
      }
      case 0x06: {  // Chunk
        if (in_chunk) c.bad("a chunk inside a chunk");
        r.uint(8);  // message start time
        r.uint(8);  // message end time
        const std::uint64_t size = r.uint(8);
        const auto crc = static_cast<std::uint32_t>(r.uint(4));
        const std::string compression = r.string();
        if (!compression.empty()) r.bad("a chunk compressed with " + compression + " (only uncompressed chunks are read)");
        const std::uint64_t records = r.uint(8);
        r.need(records);
        if (records != size) r.bad("chunk sizes disagree");
        if (crc != 0 && crc32_ieee(r.bytes.data() + r.at, records) != crc) r.bad("chunk CRC mismatch (corrupt file)");
        Cursor inner{r.path, r.bytes, r.at, r.at + static_cast<std::size_t>(records)};
        scan(inner, true, messages);
        break;
      }
      case 0x0F: {  // DataEnd: the data section is over; its CRC covers everything before this record
        const auto crc = static_cast<std::uint32_t>(r.uint(4));
        if (crc != 0 && crc32_ieee(c.bytes.data(), record_at) != crc) {
          c.at = record_at;
          c.bad("data section CRC mismatch (corrupt file)");
        }
        return;  // the summary repeats what was read
      }
      case 0x02:  // Footer without DataEnd: an older or minimal writer
        return;
      default:  // indexes, statistics, attachments, metadata, unknown opcodes: not needed to replay
        break;
    }
  }
  if (!in_chunk) {
    c.bad("the file ends without a DataEnd or Footer record");
  }
}

void McapReader::for_each_message(
    const std::function<void(const McapChannel&, const McapMessage&)>& on_message) const {
  for (const McapMessage& m : messages_) on_message(channels_.at(m.channel_id), m);
}

}  // namespace focusdepth
