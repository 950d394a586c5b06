#include "common/mcap/mcap_writer.h"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <stdexcept>

namespace erc::mcap {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The specification's serialization: little-endian integers, strings and byte fields with a
// length prefix, maps and arrays with their byte length first.
void u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <class T>
void le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}
void u16(std::string& b, std::uint16_t v) { le(b, v); }
void u32(std::string& b, std::uint32_t v) { le(b, v); }
void u64(std::string& b, std::uint64_t v) { le(b, v); }
void text(std::string& b, std::string_view s) {
  u32(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
// A Map<K, V>, or an Array of pairs: its entries, after their byte length.
template <class Pairs, class Key, class Value>
void pairs(std::string& b, const Pairs& entries, Key key, Value value) {
  std::string body;
  for (const auto& [k, v] : entries) {
    key(body, k);
    value(body, v);
  }
  text(b, body);
}

std::string record(Op op, const std::string& content) {
  std::string r;
  u8(r, op);
  u64(r, content.size());
  r += content;
  return r;
}

std::string schema_record(std::uint16_t id, const Schema& s) {
  std::string c;
  u16(c, id);
  text(c, s.name);
  text(c, s.encoding);
  text(c, s.data);
  return record(kSchema, c);
}

std::string channel_record(std::uint16_t id, const Channel& ch) {
  std::string c;
  u16(c, id);
  u16(c, ch.schema_id);
  text(c, ch.topic);
  text(c, ch.message_encoding);
  pairs(c, ch.metadata, text, text);
  return record(kChannel, c);
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(std::string_view data, std::uint32_t crc) {
  const std::array<std::uint32_t, 256>& table = crc_table();
  crc = ~crc;
  for (char ch : data) crc = table[(crc ^ static_cast<std::uint8_t>(ch)) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

Writer::Writer(std::ostream& out, WriterOptions options) : out_(out), options_(std::move(options)) {
  put(kMagic);
  std::string c;
  text(c, options_.profile);
  text(c, options_.library);
  put(record(kHeader, c));
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports it when called
  }
}

std::uint16_t Writer::add_schema(Schema schema) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  schema_records_.push_back(schema_record(id, schema));
  chunk_ += schema_records_.back();
  return id;
}

std::uint16_t Writer::add_channel(Channel channel) {
  if (channel.schema_id > schema_records_.size()) {
    throw std::invalid_argument("mcap: channel " + channel.topic + ": no schema " + std::to_string(channel.schema_id));
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  channel_records_.push_back(channel_record(id, channel));
  chunk_ += channel_records_.back();
  channel_counts_[id];  // a channel with no message counts 0
  return id;
}

void Writer::write(const Message& m) {
  if (closed_) throw std::logic_error("mcap: write after close");
  if (m.channel_id == 0 || m.channel_id > channel_records_.size()) {
    throw std::invalid_argument("mcap: no channel " + std::to_string(m.channel_id));
  }
  chunk_index_[m.channel_id].emplace_back(m.log_time_ns, chunk_.size());
  std::string c;
  u16(c, m.channel_id);
  u32(c, m.sequence);
  u64(c, m.log_time_ns);
  u64(c, m.publish_time_ns);
  c.append(m.data);
  chunk_ += record(kMessage, c);
  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, m.log_time_ns) : m.log_time_ns;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, m.log_time_ns) : m.log_time_ns;
  start_time_ = message_count_ > 0 ? std::min(start_time_, m.log_time_ns) : m.log_time_ns;
  end_time_ = message_count_ > 0 ? std::max(end_time_, m.log_time_ns) : m.log_time_ns;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[m.channel_id];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void Writer::put(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error("mcap: cannot write");
  offset_ += bytes.size();
  data_crc_ = crc32(bytes, data_crc_);
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::string stored;
  const bool zstd = options_.compression == Compression::kZstd;
  if (zstd) {
    stored.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(stored.data(), stored.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    stored.resize(n);
  }
  const std::string& records = zstd ? stored : chunk_;
  ChunkIndexEntry e;
  e.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  e.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  e.compressed_size = records.size();
  e.uncompressed_size = chunk_.size();
  std::string c;
  u64(c, e.start_time);
  u64(c, e.end_time);
  u64(c, chunk_.size());
  u32(c, crc32(chunk_));
  text(c, zstd ? "zstd" : "");
  u64(c, records.size());
  c += records;
  e.offset = offset_;
  const std::string chunk = record(kChunk, c);
  e.length = chunk.size();
  put(chunk);
  // One message index per channel of the chunk, by channel id.
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string index;
    u16(index, channel);
    pairs(index, entries, u64, u64);
    e.message_index_offsets[channel] = offset_;
    put(record(kMessageIndex, index));
  }
  e.message_index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(e));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  std::string end;
  u32(end, data_crc_);
  put(record(kDataEnd, end));

  // The summary: each group of records of one opcode, and where each group starts.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const std::string& r : records) summary += r;
    groups.push_back({op, {start, summary_start + summary.size() - start}});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  std::string stats;
  u64(stats, message_count_);
  u16(stats, static_cast<std::uint16_t>(schema_records_.size()));
  u32(stats, static_cast<std::uint32_t>(channel_records_.size()));
  u32(stats, 0);  // attachments
  u32(stats, 0);  // metadata
  u32(stats, static_cast<std::uint32_t>(chunks_.size()));
  u64(stats, message_count_ > 0 ? start_time_ : 0);
  u64(stats, message_count_ > 0 ? end_time_ : 0);
  pairs(stats, channel_counts_, u16, u64);
  group(kStatistics, {record(kStatistics, stats)});
  std::vector<std::string> indexes;
  for (const ChunkIndexEntry& e : chunks_) {
    std::string c;
    u64(c, e.start_time);
    u64(c, e.end_time);
    u64(c, e.offset);
    u64(c, e.length);
    pairs(c, e.message_index_offsets, u16, u64);
    u64(c, e.message_index_length);
    text(c, options_.compression == Compression::kZstd ? "zstd" : "");
    u64(c, e.compressed_size);
    u64(c, e.uncompressed_size);
    indexes.push_back(record(kChunkIndex, c));
  }
  group(kChunkIndex, indexes);
  const std::uint64_t offsets_start = summary_start + summary.size();
  for (const auto& [op, where] : groups) {
    std::string c;
    u8(c, op);
    u64(c, where.first);
    u64(c, where.second);
    summary += record(kSummaryOffset, c);
  }
  // The footer; its CRC covers the summary, the summary offsets and the footer up to itself.
  std::string footer;
  u8(footer, kFooter);
  u64(footer, 8 + 8 + 4);
  u64(footer, summary_start);
  u64(footer, offsets_start);
  const std::uint32_t summary_crc = crc32(footer, crc32(summary));
  u32(footer, summary_crc);
  put(summary);
  put(footer);
  put(kMagic);
  out_.flush();
  if (!out_) throw std::runtime_error("mcap: cannot write");
}

}  // namespace erc::mcap
