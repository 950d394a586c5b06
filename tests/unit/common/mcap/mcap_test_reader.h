// A minimal MCAP reader for the tests: the records of a file with their offsets, and a chunk's
// records (zstd or stored).
#pragma once

#include <gtest/gtest.h>
#include <zstd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace erc::mcap::test {

struct Record {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;
  std::string content;
};

template <class T>
T le_at(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b.at(at + i))) << (8 * i);
  return static_cast<T>(v);
}

// Records from `at` to the end of `bytes` (a file without its magic, or a chunk's records).
inline std::vector<Record> records(const std::string& bytes, std::size_t at, std::size_t end) {
  std::vector<Record> out;
  while (at < end) {
    Record r;
    r.op = static_cast<std::uint8_t>(bytes.at(at));
    r.offset = at;
    const auto len = le_at<std::uint64_t>(bytes, at + 1);
    r.content = bytes.substr(at + 9, len);
    EXPECT_EQ(r.content.size(), len) << "record at " << at << " runs past the end";
    at += 9 + len;
    out.push_back(r);
  }
  return out;
}

struct File {
  std::string bytes;
  std::vector<Record> all;  // between the magics
  const Record& first(std::uint8_t op) const {
    for (const Record& r : all) {
      if (r.op == op) return r;
    }
    throw std::runtime_error("no record " + std::to_string(op));
  }
  std::vector<const Record*> each(std::uint8_t op) const {
    std::vector<const Record*> out;
    for (const Record& r : all) {
      if (r.op == op) out.push_back(&r);
    }
    return out;
  }
};

inline const std::string kMagic("\x89MCAP0\r\n", 8);

inline File parse(std::string bytes) {
  File f;
  f.bytes = std::move(bytes);
  EXPECT_EQ(f.bytes.substr(0, 8), kMagic);
  EXPECT_EQ(f.bytes.substr(f.bytes.size() - 8), kMagic);
  f.all = records(f.bytes, 8, f.bytes.size() - 8);
  return f;
}

// The records inside a chunk record's content (decompressed when zstd).
inline std::vector<Record> chunk_records(const Record& chunk) {
  const std::string& c = chunk.content;
  const auto uncompressed_size = le_at<std::uint64_t>(c, 16);
  const auto compression_length = le_at<std::uint32_t>(c, 28);
  const std::string compression = c.substr(32, compression_length);
  const std::size_t at = 32 + compression_length;
  const auto size = le_at<std::uint64_t>(c, at);
  std::string data = c.substr(at + 8, size);
  if (compression == "zstd") {
    std::string plain(uncompressed_size, '\0');
    const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size());
    EXPECT_FALSE(ZSTD_isError(n));
    data = std::move(plain);
  }
  return records(data, 0, data.size());
}

}  // namespace erc::mcap::test
