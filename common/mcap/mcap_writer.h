// An MCAP writer (https://mcap.dev/spec, major version 0): the container the robotics tools
// open (Foxglove, rosbag2's default storage, the mcap CLI). Debian 12 packages no MCAP library,
// so this is a small one of our own, for writing only. A file it writes has every optional part
// a reader's index wants: the data section in chunks (compressed with zstd, or stored), each
// chunk followed by a message index per channel, then a summary section (the schemas and
// channels again, the statistics, a chunk index per chunk), the summary offsets and the footer,
// with every CRC filled in. A schema and a channel go into the open chunk when they are added,
// and the summary groups come in the order schemas, channels, statistics, chunk indexes: with
// stored chunks, a file is then byte for byte what the specification's conformance examples
// hold for the same records.
//
// Pure: bytes go to a std::ostream the caller owns; the same calls give the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace erc::mcap {

// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `data`, continuing from `crc` (0 to start).
std::uint32_t crc32(std::string_view data, std::uint32_t crc = 0);

enum class Compression { kNone, kZstd };

struct WriterOptions {
  std::string profile;  // the header's profile ("" or a well-known one, e.g. "ros2")
  std::string library = "erc";
  Compression compression = Compression::kZstd;
  // A chunk is closed once its records reach this many bytes (uncompressed).
  std::size_t chunk_bytes = 1 << 20;
  // zstd's fast level -1: 3 % larger files than level 1 for the paper's run, and 7 % less of an
  // in-process recorded run's CPU; level 3 made the file another 3 % smaller and the recording a
  // quarter slower.
  int zstd_level = -1;
};

struct Schema {
  std::string name;
  std::string encoding;  // e.g. "omgidl", "jsonschema"
  std::string data;      // the schema's text, as the encoding says
};

struct Channel {
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // e.g. "cdr", "json"
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string_view data;
};

class Writer {
 public:
  // Writes the magic and the header at once. Throws std::runtime_error when `out` fails.
  Writer(std::ostream& out, WriterOptions options = {});
  ~Writer();  // closes, if close() was not called (errors then go unreported)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids from 1 in the order added; each record goes into the open chunk, and into the summary.
  std::uint16_t add_schema(Schema schema);
  std::uint16_t add_channel(Channel channel);  // throws std::invalid_argument for an unknown schema id

  // Throws std::invalid_argument for an unknown channel id, std::runtime_error when `out` fails.
  void write(const Message& message);

  // Writes the last chunk, the data end, the summary, the summary offsets, the footer and the
  // closing magic. Nothing can be written after it; a second call does nothing.
  void close();

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time = 0, end_time = 0;
    std::uint64_t offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0;
    std::uint64_t compressed_size = 0, uncompressed_size = 0;
  };

  void put(std::string_view bytes);  // to the file, counted and in the data section's CRC
  void flush_chunk();

  struct FreeZstd {
    void operator()(void* context) const;
  };

  std::ostream& out_;
  WriterOptions options_;
  std::unique_ptr<void, FreeZstd> zstd_;  // the compression context (ZSTD_CCtx), made at the first chunk
  std::unique_ptr<char[]> compressed_;    // the compressed chunk
  std::size_t compressed_capacity_ = 0;
  std::uint64_t offset_ = 0;     // bytes written so far
  std::uint32_t data_crc_ = 0;  // of everything written, until the data end
  std::vector<std::string> schema_records_, channel_records_;  // as written, for the summary
  // The open chunk: its records, its messages' time range, and per channel each message's log
  // time and offset in the records.
  std::string chunk_;
  bool chunk_has_messages_ = false;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunks_;
  // Statistics.
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  bool closed_ = false;
};

}  // namespace erc::mcap
