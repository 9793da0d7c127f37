// McapReader against McapWriter's files (a round trip across chunks) and against damaged ones.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "config/config_error.hpp"
#include "io/mcap_reader.hpp"
#include "io/mcap_writer.hpp"
#include "io_test_util.hpp"

using namespace focusdepth;
using focusdepth::testing::TempDir;

namespace {

std::string recording(std::size_t chunk_size) {
  std::ostringstream out;
  McapWriter w(out, {"", "test", chunk_size});
  const auto s = w.add_schema("m::A", "omgidl", "module m { struct A { long x; }; };");
  const auto a = w.add_channel(s, "a", "cdr", {{"k", "v"}});
  const auto b = w.add_channel(s, "b", "cdr");
  for (std::uint32_t i = 0; i < 20; ++i) {
    const std::string data = "payload " + std::to_string(i) + std::string(i * 7, '.');
    w.write_message(i % 4 == 0 ? b : a, i, 1000 + i, 500 + i, data.data(), data.size());
  }
  w.finish();
  return out.str();
}

std::string write(const TempDir& d, const std::string& bytes) {
  const std::string path = d / "r.mcap";
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace

TEST(McapReader, ReadsBackWhatTheWriterWroteAcrossChunks) {
  TempDir d;
  for (std::size_t chunk : {std::size_t{64}, std::size_t{1} << 20}) {
    const McapReader r(write(d, recording(chunk)));
    EXPECT_EQ(r.library(), "test");
    ASSERT_EQ(r.schemas().size(), 1u);
    EXPECT_EQ(r.schemas().at(1).name, "m::A");
    EXPECT_EQ(r.schemas().at(1).data, "module m { struct A { long x; }; };");
    ASSERT_EQ(r.channels().size(), 2u);
    EXPECT_EQ(r.channels().at(0).topic, "a");
    EXPECT_EQ(r.channels().at(0).metadata.at("k"), "v");
    std::uint32_t n = 0;
    r.for_each_message([&](const McapChannel& c, const McapMessage& m) {
      EXPECT_EQ(m.sequence, n);
      EXPECT_EQ(c.topic, n % 4 == 0 ? "b" : "a");
      EXPECT_EQ(m.log_time, 1000u + n);
      EXPECT_EQ(m.publish_time, 500u + n);
      EXPECT_EQ(m.data, "payload " + std::to_string(n) + std::string(n * 7, '.'));
      ++n;
    });
    EXPECT_EQ(n, 20u) << "chunk size " << chunk;
  }
}

TEST(McapReader, RefusesDamagedFilesNamingWhere) {
  TempDir d;
  const std::string good = recording(1 << 20);
  const auto message_of = [&](const std::string& bytes) {
    try {
      McapReader r(write(d, bytes));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message_of("not an mcap file at all").find("not an MCAP file"), std::string::npos);
  EXPECT_NE(message_of(good.substr(0, good.size() / 2)).find("did not finish"), std::string::npos);
  std::string flipped = good;
  flipped[good.find("payload 3") + 2] ^= 0x20;
  EXPECT_NE(message_of(flipped).find("chunk CRC mismatch"), std::string::npos) << message_of(flipped);
  std::string cut = good.substr(0, 40) + good.substr(good.size() - 8);  // magic, header, half a chunk, magic
  EXPECT_NE(message_of(cut).find("byte "), std::string::npos) << message_of(cut);
}
