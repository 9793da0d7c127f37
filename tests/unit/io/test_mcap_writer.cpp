// The writer's bytes against the MCAP specification, spelled out by hand for a tiny file (one schema, one channel,
// two messages): every record's opcode, length and fields, the offsets the summary gives and the CRCs.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>

#include "io/mcap_writer.hpp"

using namespace focusdepth;

namespace {

// Hand-written little-endian fixture pieces (deliberately not the writer's helpers).
std::string bytes(std::initializer_list<int> b) {
  std::string s;
  for (int v : b) s.push_back(static_cast<char>(v));
  return s;
}
std::string u64(std::uint64_t v) {
  std::string s;
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}
std::uint64_t read_u64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}
std::uint32_t read_u32(const std::string& s, std::size_t at) {
  return static_cast<std::uint32_t>(read_u64(s.substr(at, 4) + std::string(4, '\0'), 0));
}

std::string tiny_file() {
  std::ostringstream out;
  McapWriter w(out, {"", "fd", 1 << 20});
  const auto schema = w.add_schema("m::T", "omgidl", "struct T{};");
  const auto channel = w.add_channel(schema, "t", "cdr", {{"k", "v"}});
  w.write_message(channel, 1, 100, 90, "AB", 2);
  w.write_message(channel, 2, 200, 190, "C", 1);
  w.finish();
  return out.str();
}

}  // namespace

TEST(Crc32, MatchesTheZlibCheckValue) {
  EXPECT_EQ(crc32_ieee("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32_ieee("6789", 4, crc32_ieee("12345", 5)), 0xCBF43926u) << "continuing must equal one pass";
}

TEST(McapWriter, TinyFileHasTheSpecifiedDataSection) {
  const std::string f = tiny_file();
  const std::string magic = bytes({0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'});
  // Header: opcode 1, length 10, profile "" (u32 0), library "fd".
  const std::string header = bytes({0x01}) + u64(10) + bytes({0, 0, 0, 0, 2, 0, 0, 0, 'f', 'd'});
  // Schema: id 1, name "m::T", encoding "omgidl", data (u32-prefixed) "struct T{};" : 2+8+10+15 = 35 bytes.
  const std::string schema = bytes({0x03}) + u64(35) + bytes({1, 0, 4, 0, 0, 0, 'm', ':', ':', 'T', 6, 0, 0, 0}) +
                             "omgidl" + bytes({11, 0, 0, 0}) + "struct T{};";
  // Channel: id 0, schema 1, topic "t", encoding "cdr", metadata map (u32 byte length 10) {"k": "v"}.
  const std::string channel = bytes({0x04}) + u64(30) +
                              bytes({0, 0, 1, 0, 1, 0, 0, 0, 't', 3, 0, 0, 0, 'c', 'd', 'r', 10, 0, 0, 0,
                                     1, 0, 0, 0, 'k', 1, 0, 0, 0, 'v'});
  // Messages: channel 0, sequence, log time, publish time, then the data to the record's end.
  const std::string m1 = bytes({0x05}) + u64(24) + bytes({0, 0, 1, 0, 0, 0}) + u64(100) + u64(90) + "AB";
  const std::string m2 = bytes({0x05}) + u64(23) + bytes({0, 0, 2, 0, 0, 0}) + u64(200) + u64(190) + "C";
  const std::string records = schema + channel + m1 + m2;
  // Chunk: start 100, end 200, uncompressed size, CRC, compression "", records with a u64 length.
  const std::string chunk_body = u64(100) + u64(200) + u64(records.size()) + std::string(4, '?') +
                                 bytes({0, 0, 0, 0}) + u64(records.size()) + records;
  const std::string chunk_head = bytes({0x06}) + u64(chunk_body.size());

  std::size_t at = 0;
  ASSERT_EQ(f.substr(at, 8), magic);
  at += 8;
  ASSERT_EQ(f.substr(at, header.size()), header);
  at += header.size();
  const std::size_t chunk_at = at;
  ASSERT_EQ(f.substr(at, 9 + 24), chunk_head + chunk_body.substr(0, 24));
  EXPECT_EQ(read_u32(f, at + 9 + 24), crc32_ieee(records.data(), records.size())) << "uncompressed_crc";
  ASSERT_EQ(f.substr(at + 9 + 28), chunk_body.substr(28, chunk_body.size() - 28) + f.substr(at + 9 + chunk_body.size()))
      << "compression and records";
  at += 9 + chunk_body.size();
  // MessageIndex for channel 0: (100, offset of m1 in the records), (200, offset of m2).
  const std::string index = bytes({0x07}) + u64(38) + bytes({0, 0, 32, 0, 0, 0}) + u64(100) +
                            u64(schema.size() + channel.size()) + u64(200) +
                            u64(schema.size() + channel.size() + m1.size());
  ASSERT_EQ(f.substr(at, index.size()), index);
  const std::size_t index_at = at;
  at += index.size();
  // DataEnd: CRC of everything before it.
  ASSERT_EQ(f.substr(at, 9), bytes({0x0F}) + u64(4));
  EXPECT_EQ(read_u32(f, at + 9), crc32_ieee(f.data(), at)) << "data_section_crc";
  at += 13;
  const std::size_t summary_at = at;

  // Footer (the last 8 + 29 bytes): summary_start, summary_offset_start, summary CRC, then the magic again.
  ASSERT_GE(f.size(), at + 37);
  const std::size_t footer_at = f.size() - 8 - 29;
  EXPECT_EQ(f.substr(f.size() - 8), magic);
  ASSERT_EQ(f.substr(footer_at, 9), bytes({0x02}) + u64(20));
  EXPECT_EQ(read_u64(f, footer_at + 9), summary_at);
  const std::size_t offsets_at = read_u64(f, footer_at + 17);
  EXPECT_EQ(read_u32(f, footer_at + 25), crc32_ieee(f.data() + summary_at, footer_at + 25 - summary_at))
      << "summary_crc runs from the summary through summary_offset_start";

  // Summary: the schema and channel again, byte for byte, then Statistics, then the ChunkIndex.
  ASSERT_EQ(f.substr(at, schema.size() + channel.size()), schema + channel);
  at += schema.size() + channel.size();
  const std::string stats = bytes({0x0B}) + u64(8 + 2 + 4 * 4 + 16 + 4 + 10) + u64(2) + bytes({1, 0}) +
                            bytes({1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0}) + u64(100) + u64(200) +
                            bytes({10, 0, 0, 0, 0, 0}) + u64(2);
  ASSERT_EQ(f.substr(at, stats.size()), stats);
  const std::size_t stats_at = at;
  at += stats.size();
  const std::size_t chunk_length = 9 + chunk_body.size();
  const std::string chunk_index = bytes({0x08}) + u64(8 * 4 + 4 + 10 + 8 + 4 + 16) + u64(100) + u64(200) +
                                  u64(chunk_at) + u64(chunk_length) + bytes({10, 0, 0, 0, 0, 0}) + u64(index_at) +
                                  u64(index.size()) + bytes({0, 0, 0, 0}) + u64(records.size()) +
                                  u64(records.size());
  ASSERT_EQ(f.substr(at, chunk_index.size()), chunk_index);
  at += chunk_index.size();
  ASSERT_EQ(at, offsets_at) << "summary offsets follow the groups";
  // One SummaryOffset per group: opcode, start, length.
  const auto offset = [&](int op, std::size_t start, std::size_t length) {
    return bytes({0x0E}) + u64(17) + bytes({op}) + u64(start) + u64(length);
  };
  const std::string offsets = offset(0x03, summary_at, schema.size()) +
                              offset(0x04, summary_at + schema.size(), channel.size()) +
                              offset(0x0B, stats_at, stats.size()) + offset(0x08, stats_at + stats.size(),
                                                                            chunk_index.size());
  ASSERT_EQ(f.substr(at, offsets.size()), offsets);
  EXPECT_EQ(at + offsets.size(), footer_at);
}

TEST(McapWriter, SplitsChunksAtTheConfiguredSize) {
  std::ostringstream out;
  McapWriter w(out, {"", "fd", 64});
  const auto c = w.add_channel(0, "raw", "application/octet-stream");
  const std::string payload(40, 'x');
  for (std::uint32_t i = 0; i < 5; ++i) w.write_message(c, i, 10 * i, 10 * i, payload.data(), payload.size());
  w.finish();
  const std::string f = out.str();
  std::size_t chunks = 0;
  for (std::size_t at = 8; at + 9 <= f.size() - 8;) {  // walk the top-level records
    if (f[at] == 0x06) ++chunks;
    at += 9 + read_u64(f, at + 1);
  }
  EXPECT_EQ(chunks, 5u) << "each 63-byte message fills a 64-byte chunk";
  EXPECT_EQ(w.message_count(), 5u);
  EXPECT_EQ(w.message_count(c), 5u);
}

TEST(McapWriter, RefusesUnknownChannelsAndUseAfterFinish) {
  std::ostringstream out;
  McapWriter w(out);
  EXPECT_ANY_THROW(w.write_message(0, 0, 0, 0, "", 0));
  EXPECT_ANY_THROW(w.add_channel(3, "t", "cdr"));
  w.finish();
  EXPECT_ANY_THROW(w.add_schema("a", "b", "c"));
}
