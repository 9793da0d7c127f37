#include "io/image_header.hpp"

#include <cctype>
#include <cstring>

namespace focusdepth {
namespace {

using Bytes = std::span<const std::uint8_t>;

std::uint32_t be16(Bytes b, std::size_t at) { return (std::uint32_t{b[at]} << 8) | b[at + 1]; }
std::uint32_t be32(Bytes b, std::size_t at) { return (be16(b, at) << 16) | be16(b, at + 2); }
std::uint32_t le16(Bytes b, std::size_t at) { return (std::uint32_t{b[at + 1]} << 8) | b[at]; }
std::uint32_t le32(Bytes b, std::size_t at) { return (le16(b, at + 2) << 16) | le16(b, at); }

bool starts_with(Bytes b, const char* magic, std::size_t n) {
  return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

std::optional<ImageHeader> png(Bytes b) {
  // Signature, then the first chunk must be IHDR: length 13, width and height big-endian.
  if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return std::nullopt;
  return ImageHeader{"PNG", be32(b, 16), be32(b, 20)};
}

std::optional<ImageHeader> tiff(Bytes b) {
  const bool little = b[0] == 'I';
  auto u16 = [&](std::size_t at) { return little ? le16(b, at) : be16(b, at); };
  auto u32 = [&](std::size_t at) { return little ? le32(b, at) : be32(b, at); };
  const std::uint64_t ifd = u32(4);
  if (ifd + 2 > b.size()) return std::nullopt;
  const std::uint64_t entries = u16(ifd);
  std::optional<std::uint64_t> width, height;
  for (std::uint64_t i = 0; i < entries; ++i) {
    const std::uint64_t at = ifd + 2 + 12 * i;
    if (at + 12 > b.size()) return std::nullopt;
    const std::uint32_t tag = u16(at), type = u16(at + 2);
    if (tag != 256 && tag != 257) continue;
    std::uint64_t value = 0;
    if (type == 3) value = u16(at + 8);        // SHORT
    else if (type == 4) value = u32(at + 8);   // LONG
    else return std::nullopt;
    (tag == 256 ? width : height) = value;
  }
  if (!width || !height) return std::nullopt;
  return ImageHeader{"TIFF", *width, *height};
}

std::optional<ImageHeader> jpeg(Bytes b) {
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;
    const std::uint8_t marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    const std::size_t length = be16(b, at + 2);
    if (length < 2) return std::nullopt;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (at + 9 > b.size()) return std::nullopt;
      return ImageHeader{"JPEG", be16(b, at + 7), be16(b, at + 5)};
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan data before any frame header
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<ImageHeader> bmp(Bytes b) {
  if (b.size() < 26) return std::nullopt;
  const std::int64_t width = static_cast<std::int32_t>(le32(b, 18));
  const std::int64_t height = static_cast<std::int32_t>(le32(b, 22));  // negative: stored top-down
  return ImageHeader{"BMP", static_cast<std::uint64_t>(width < 0 ? -width : width),
                     static_cast<std::uint64_t>(height < 0 ? -height : height)};
}

std::optional<ImageHeader> pnm(Bytes b) {
  // "P5", then width and height as decimal text, separated by whitespace and # comments.
  std::size_t at = 2;
  auto number = [&]() -> std::optional<std::uint64_t> {
    for (;;) {
      while (at < b.size() && std::isspace(b[at])) ++at;
      if (at < b.size() && b[at] == '#') {
        while (at < b.size() && b[at] != '\n') ++at;
        continue;
      }
      break;
    }
    std::uint64_t v = 0;
    std::size_t digits = 0;
    while (at < b.size() && std::isdigit(b[at]) && digits < 12) {
      v = v * 10 + (b[at++] - '0');
      ++digits;
    }
    if (digits == 0 || (at < b.size() && std::isdigit(b[at]))) return std::nullopt;
    return v;
  };
  const auto width = number();
  const auto height = width ? number() : std::nullopt;
  if (!height) return std::nullopt;
  return ImageHeader{"PNM", *width, *height};
}

}  // namespace

std::optional<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes) {
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8)) return png(bytes);
  if (bytes.size() >= 8 && (starts_with(bytes, "II*\0", 4) || starts_with(bytes, "MM\0*", 4))) return tiff(bytes);
  if (starts_with(bytes, "\xFF\xD8\xFF", 3)) return jpeg(bytes);
  if (starts_with(bytes, "BM", 2)) return bmp(bytes);
  if (bytes.size() >= 3 && bytes[0] == 'P' && std::strchr("2356", bytes[1]) && bytes[1] != 0 &&
      std::isspace(bytes[2]))
    return pnm(bytes);
  return std::nullopt;
}

}  // namespace focusdepth
