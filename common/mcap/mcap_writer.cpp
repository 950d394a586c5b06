#include "common/mcap/mcap_writer.h"

#include <zlib.h>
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

// The specification's serialization, as a builder: little-endian integers, strings and byte
// fields after their length, maps and arrays of pairs after their byte length.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) {
    bytes_.push_back(static_cast<char>(v));
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v); }
  Bytes& u32(std::uint32_t v) { return le(v); }
  Bytes& u64(std::uint64_t v) { return le(v); }
  Bytes& text(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    return raw(s);
  }
  Bytes& raw(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  // A Map<K, V>, or an Array of pairs, each half written by `key` and `value` (e.g. &Bytes::u16).
  template <class Pairs, class Key, class Value>
  Bytes& pairs(const Pairs& entries, Key key, Value value) {
    Bytes body;
    for (const auto& [k, v] : entries) {
      (body.*key)(k);
      (body.*value)(v);
    }
    return text(body.bytes_);
  }
  // These bytes as the content of a record: its opcode and length first.
  std::string record(Op op) const { return Bytes().u8(op).u64(bytes_.size()).raw(bytes_).bytes_; }
  const std::string& str() const { return bytes_; }

 private:
  template <class T>
  Bytes& le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) u8(static_cast<std::uint8_t>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
    return *this;
  }
  std::string bytes_;
};

// `v` little-endian at the end of `out`.
template <class T>
void append_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}

std::string schema_record(std::uint16_t id, const Schema& s) {
  return Bytes().u16(id).text(s.name).text(s.encoding).text(s.data).record(kSchema);
}

std::string channel_record(std::uint16_t id, const Channel& ch) {
  return Bytes()
      .u16(id)
      .u16(ch.schema_id)
      .text(ch.topic)
      .text(ch.message_encoding)
      .pairs(ch.metadata, &Bytes::text, &Bytes::text)
      .record(kChannel);
}

}  // namespace

// zlib's, which is this CRC, several bytes at a time (a table a byte was a tenth of a recorded
// in-process run).
std::uint32_t crc32(std::string_view data, std::uint32_t crc) {
  return static_cast<std::uint32_t>(::crc32_z(crc, reinterpret_cast<const Bytef*>(data.data()), data.size()));
}

Writer::Writer(std::ostream& out, WriterOptions options) : out_(out), options_(std::move(options)) {
  chunk_.reserve(options_.chunk_bytes + (64 << 10));  // a chunk grows in place, not by copies
  put(kMagic);
  put(Bytes().text(options_.profile).text(options_.library).record(kHeader));
}

void Writer::FreeZstd::operator()(void* context) const { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(context)); }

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
  // Straight into the chunk (the builder's two copies of every message were a tenth of a
  // recording's cost): opcode, length, channel, sequence, log and publish times, data.
  chunk_.push_back(static_cast<char>(kMessage));
  append_le<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + m.data.size());
  append_le(chunk_, m.channel_id);
  append_le(chunk_, m.sequence);
  append_le(chunk_, m.log_time_ns);
  append_le(chunk_, m.publish_time_ns);
  chunk_.append(m.data);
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
  const bool zstd = options_.compression == Compression::kZstd;
  std::string_view records = chunk_;
  if (zstd) {
    // One context and one output buffer for every chunk: a new one each time was a fresh
    // allocation of several megabytes, and its page faults, per chunk.
    if (!zstd_) zstd_.reset(ZSTD_createCCtx());
    const std::size_t bound = ZSTD_compressBound(chunk_.size());
    if (compressed_capacity_ < bound) {
      compressed_.reset(new char[bound]);
      compressed_capacity_ = bound;
    }
    const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_.get()), compressed_.get(), bound, chunk_.data(),
                                            chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    records = std::string_view(compressed_.get(), n);
  }
  ChunkIndexEntry e;
  e.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  e.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  e.compressed_size = records.size();
  e.uncompressed_size = chunk_.size();
  e.offset = offset_;
  // The record's fields, then the (compressed) records straight from their buffer: copied into
  // one string with the fields, they were two copies of every chunk and their page faults.
  const std::string fields = Bytes()
                                 .u64(e.start_time)
                                 .u64(e.end_time)
                                 .u64(chunk_.size())
                                 .u32(crc32(chunk_))
                                 .text(zstd ? "zstd" : "")
                                 .u64(records.size())
                                 .str();
  put(Bytes().u8(kChunk).u64(fields.size() + records.size()).raw(fields).str());
  put(records);
  e.length = 1 + 8 + fields.size() + records.size();
  // One message index per channel of the chunk, by channel id.
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    e.message_index_offsets[channel] = offset_;
    put(Bytes().u16(channel).pairs(entries, &Bytes::u64, &Bytes::u64).record(kMessageIndex));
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
  put(Bytes().u32(data_crc_).record(kDataEnd));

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
  group(kStatistics, {Bytes()
                          .u64(message_count_)
                          .u16(static_cast<std::uint16_t>(schema_records_.size()))
                          .u32(static_cast<std::uint32_t>(channel_records_.size()))
                          .u32(0)  // attachments
                          .u32(0)  // metadata
                          .u32(static_cast<std::uint32_t>(chunks_.size()))
                          .u64(message_count_ > 0 ? start_time_ : 0)
                          .u64(message_count_ > 0 ? end_time_ : 0)
                          .pairs(channel_counts_, &Bytes::u16, &Bytes::u64)
                          .record(kStatistics)});
  std::vector<std::string> indexes;
  for (const ChunkIndexEntry& e : chunks_) {
    indexes.push_back(Bytes()
                          .u64(e.start_time)
                          .u64(e.end_time)
                          .u64(e.offset)
                          .u64(e.length)
                          .pairs(e.message_index_offsets, &Bytes::u16, &Bytes::u64)
                          .u64(e.message_index_length)
                          .text(options_.compression == Compression::kZstd ? "zstd" : "")
                          .u64(e.compressed_size)
                          .u64(e.uncompressed_size)
                          .record(kChunkIndex));
  }
  group(kChunkIndex, indexes);
  const std::uint64_t offsets_start = summary_start + summary.size();
  for (const auto& [op, where] : groups) {
    summary += Bytes().u8(op).u64(where.first).u64(where.second).record(kSummaryOffset);
  }
  // The footer; its CRC covers the summary, the summary offsets and the footer up to itself.
  Bytes footer;
  footer.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(offsets_start);
  footer.u32(crc32(footer.str(), crc32(summary)));
  put(summary);
  put(footer.str());
  put(kMagic);
  out_.flush();
  if (!out_) throw std::runtime_error("mcap: cannot write");
}

}  // namespace erc::mcap
