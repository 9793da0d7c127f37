#include "io/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "config/config_error.hpp"

namespace focusdepth {
namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;

enum Opcode : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Little-endian primitives of the spec, appended to a byte string.
void put_u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <class T>
void put_le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}
void put_u16(std::string& b, std::uint16_t v) { put_le(b, v); }
void put_u32(std::string& b, std::uint32_t v) { put_le(b, v); }
void put_u64(std::string& b, std::uint64_t v) { put_le(b, v); }
void put_string(std::string& b, const std::string& s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

// opcode, u64 length, body.
std::string record(Opcode op, const std::string& body) {
  std::string r;
  r.reserve(9 + body.size());
  put_u8(r, op);
  put_u64(r, body.size());
  r += body;
  return r;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32_ieee(const void* data, std::size_t size, std::uint32_t crc) {
  const auto& table = crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc ^= 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

McapWriter::McapWriter(std::ostream& out, McapWriterOptions options) : out_(out), options_(std::move(options)) {
  write_out(std::string(kMagic, kMagicSize), true);
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  write_out(record(kHeader, header), true);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  check_open("add_schema");
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) throw InputError("MCAP: too many schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string body;
  put_u16(body, id);
  put_string(body, name);
  put_string(body, encoding);
  put_string(body, data);  // bytes with a u32 length: the same layout as a string
  schemas_.push_back(record(kSchema, body));
  chunk_ += schemas_.back();  // before any message that needs it, for a reader that streams
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  check_open("add_channel");
  if (schema_id > schemas_.size()) throw InputError("MCAP: channel " + topic + " names an unknown schema");
  if (channels_.size() > std::numeric_limits<std::uint16_t>::max()) throw InputError("MCAP: too many channels");
  const auto id = static_cast<std::uint16_t>(channels_.size());
  std::string body;
  put_u16(body, id);
  put_u16(body, schema_id);
  put_string(body, topic);
  put_string(body, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_string(body, map);  // a map: u32 byte length, then the pairs
  channels_.push_back(record(kChannel, body));
  chunk_ += channels_.back();
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                               std::uint64_t publish_time, const void* data, std::size_t size) {
  check_open("write_message");
  if (channel_id >= channels_.size()) throw InputError("MCAP: message on unknown channel " + std::to_string(channel_id));
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  put_u8(chunk_, kMessage);
  put_u64(chunk_, 2 + 4 + 8 + 8 + size);
  put_u16(chunk_, channel_id);
  put_u32(chunk_, sequence);
  put_u64(chunk_, log_time);
  put_u64(chunk_, publish_time);
  chunk_.append(static_cast<const char*>(data), size);
  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time) : log_time;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time) : log_time;
  chunk_has_messages_ = true;
  start_time_ = message_count_ ? std::min(start_time_, log_time) : log_time;
  end_time_ = message_count_ ? std::max(end_time_, log_time) : log_time;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

std::uint64_t McapWriter::message_count(std::uint16_t channel_id) const {
  const auto it = channel_counts_.find(channel_id);
  return it == channel_counts_.end() ? 0 : it->second;
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_, chunk_end_, position_, 0, 0, chunk_.size(), {}};
  std::string body;
  put_u64(body, chunk_start_);
  put_u64(body, chunk_end_);
  put_u64(body, chunk_.size());  // uncompressed_size
  put_u32(body, crc32_ieee(chunk_.data(), chunk_.size()));
  put_string(body, "");  // compression: none
  put_u64(body, chunk_.size());
  body += chunk_;
  const std::string chunk = record(kChunk, body);
  index.length = chunk.size();
  write_out(chunk, true);
  // The message indexes follow their chunk; a reader finds them through the chunk index's offsets.
  const std::uint64_t indexes_start = position_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });  // the spec: by log time
    std::string mi;
    put_u16(mi, channel);
    put_u32(mi, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put_u64(mi, time);
      put_u64(mi, offset);
    }
    index.index_offsets[channel] = position_;
    write_out(record(kMessageIndex, mi), true);
  }
  index.index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  chunk_start_ = chunk_end_ = 0;
}

void McapWriter::finish() {
  check_open("finish");
  flush_chunk();
  std::string data_end;
  put_u32(data_end, data_crc_);
  write_out(record(kDataEnd, data_end), false);

  // Summary: groups of one opcode each, so that a summary offset can point at each.
  const std::uint64_t summary_start = position_;
  std::uint32_t summary_crc = 0;
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto write_summary = [&](const std::string& bytes) {
    summary_crc = crc32_ieee(bytes.data(), bytes.size(), summary_crc);
    write_out(bytes, false);
  };
  const auto write_group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = position_;
    for (const std::string& r : records) write_summary(r);
    groups.push_back({op, start, position_ - start});
  };
  write_group(kSchema, schemas_);
  write_group(kChannel, channels_);
  std::string stats;
  put_u64(stats, message_count_);
  put_u16(stats, static_cast<std::uint16_t>(schemas_.size()));
  put_u32(stats, static_cast<std::uint32_t>(channels_.size()));
  put_u32(stats, 0);  // attachments
  put_u32(stats, 0);  // metadata
  put_u32(stats, static_cast<std::uint32_t>(chunk_indexes_.size()));
  put_u64(stats, start_time_);
  put_u64(stats, end_time_);
  std::string counts;
  for (const auto& [channel, n] : channel_counts_) {
    put_u16(counts, channel);
    put_u64(counts, n);
  }
  put_string(stats, counts);
  write_group(kStatistics, {record(kStatistics, stats)});
  std::vector<std::string> chunk_records;
  for (const ChunkIndex& c : chunk_indexes_) {
    std::string ci;
    put_u64(ci, c.start_time);
    put_u64(ci, c.end_time);
    put_u64(ci, c.offset);
    put_u64(ci, c.length);
    std::string offsets;
    for (const auto& [channel, offset] : c.index_offsets) {
      put_u16(offsets, channel);
      put_u64(offsets, offset);
    }
    put_string(ci, offsets);
    put_u64(ci, c.index_length);
    put_string(ci, "");  // compression
    put_u64(ci, c.size);  // compressed size = uncompressed size: no compression
    put_u64(ci, c.size);
    chunk_records.push_back(record(kChunkIndex, ci));
  }
  write_group(kChunkIndex, chunk_records);

  const std::uint64_t summary_offset_start = position_;
  for (const Group& g : groups) {
    std::string so;
    put_u8(so, g.op);
    put_u64(so, g.start);
    put_u64(so, g.length);
    write_summary(record(kSummaryOffset, so));
  }
  // The summary CRC runs through the Footer's fields up to summary_offset_start.
  std::string footer;
  put_u8(footer, kFooter);
  put_u64(footer, 8 + 8 + 4);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  summary_crc = crc32_ieee(footer.data(), footer.size(), summary_crc);
  put_u32(footer, summary_crc);
  write_out(footer, false);
  write_out(std::string(kMagic, kMagicSize), false);
  out_.flush();
  finished_ = true;
  if (!out_) throw InputError("MCAP: the output could not be written");
}

void McapWriter::write_out(const std::string& bytes, bool data_section) {
  if (data_section) data_crc_ = crc32_ieee(bytes.data(), bytes.size(), data_crc_);
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  position_ += bytes.size();
}

void McapWriter::check_open(const char* what) const {
  if (finished_) throw std::logic_error(std::string("McapWriter::") + what + " after finish()");
}

}  // namespace focusdepth
