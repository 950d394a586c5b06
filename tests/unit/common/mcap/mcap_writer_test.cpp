// The MCAP writer against the specification: the conformance examples of the MCAP project give,
// for a few sets of records, the offsets, sizes and CRCs a conforming writer produces; written
// with the same records and stored (uncompressed) chunks, ours must give the same numbers. And
// every record read back, zstd chunks decompressed, every CRC and offset checked.
#include "common/mcap/mcap_writer.h"

#include "tests/unit/common/mcap/mcap_test_reader.h"

#include <gtest/gtest.h>
#include <zstd.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace erc::mcap {
namespace {

using test::File;
using test::le_at;
using test::parse;
using test::Record;

// What the conformance examples' writers are given: no profile, no library name.
WriterOptions conformance() {
  WriterOptions o;
  o.library = "";
  o.compression = Compression::kNone;
  return o;
}

// The example records: schema "Example", channel "example", messages on it.
std::string example_file(const WriterOptions& options, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& times,
                         std::uint32_t first_sequence) {
  std::ostringstream out;
  Writer w(out, options);
  const std::uint16_t schema = w.add_schema({"Example", "c", std::string("\x04\x05\x06", 3)});
  const std::uint16_t channel = w.add_channel({schema, "example", "a", {{"foo", "bar"}}});
  std::uint32_t seq = first_sequence;
  for (const auto& [log, publish] : times) w.write({channel, seq++, log, publish, std::string_view("\x01\x02\x03", 3)});
  w.close();
  return out.str();
}

struct FooterNumbers {
  std::uint64_t summary_start, summary_offset_start;
  std::uint32_t summary_crc, data_section_crc;
};
FooterNumbers numbers(const File& f) {
  const Record& footer = f.first(0x02);
  return {le_at<std::uint64_t>(footer.content, 0), le_at<std::uint64_t>(footer.content, 8),
          le_at<std::uint32_t>(footer.content, 16), le_at<std::uint32_t>(f.first(0x0F).content, 0)};
}

TEST(McapCrc, StandardCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32("56789", crc32("1234")), 0xCBF43926u);  // continued
  EXPECT_EQ(crc32(""), 0u);
}

// Conformance example NoData with statistics and summary offsets ("st", "sum").
TEST(McapWriter, NoDataAsTheConformanceExample) {
  std::ostringstream out;
  {
    Writer w(out, conformance());
    w.close();
  }
  const File f = parse(out.str());
  const FooterNumbers n = numbers(f);
  EXPECT_EQ(n.data_section_crc, 3959079795u);
  EXPECT_EQ(n.summary_start, 38u);
  EXPECT_EQ(n.summary_offset_start, 93u);
  EXPECT_EQ(n.summary_crc, 430344505u);
  ASSERT_EQ(f.each(0x0E).size(), 1u);  // one summary offset: the statistics' group
  EXPECT_EQ(static_cast<std::uint8_t>(f.each(0x0E)[0]->content[0]), 0x0B);
  EXPECT_EQ(le_at<std::uint64_t>(f.each(0x0E)[0]->content, 9), 55u);
}

// Conformance example OneMessage with chunks, chunk and message indexes, schemas and channels
// repeated in the summary, statistics and summary offsets ("ch chx mx rch rsh st sum").
TEST(McapWriter, OneMessageAsTheConformanceExample) {
  const File f = parse(example_file(conformance(), {{2, 1}}, 10));
  const FooterNumbers n = numbers(f);
  EXPECT_EQ(n.data_section_crc, 1703938896u);
  EXPECT_EQ(n.summary_start, 233u);
  EXPECT_EQ(n.summary_offset_start, 462u);
  EXPECT_EQ(n.summary_crc, 3886418329u);
  const Record& index = f.first(0x08);
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 16), 25u);   // chunk_start_offset
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 24), 164u);  // chunk_length
  // message_index_offsets {1: 189}, then message_index_length 31
  EXPECT_EQ(le_at<std::uint32_t>(index.content, 32), 10u);
  EXPECT_EQ(le_at<std::uint16_t>(index.content, 36), 1u);
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 38), 189u);
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 46), 31u);
  // The summary offsets: schemas, channels, statistics, chunk indexes.
  const std::vector<std::tuple<int, std::uint64_t, std::uint64_t>> groups = {
      {3, 233, 34}, {4, 267, 47}, {11, 314, 65}, {8, 379, 83}};
  const std::vector<const Record*> offsets = f.each(0x0E);
  ASSERT_EQ(offsets.size(), groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(offsets[i]->content[0]), std::get<0>(groups[i])) << i;
    EXPECT_EQ(le_at<std::uint64_t>(offsets[i]->content, 1), std::get<1>(groups[i])) << i;
    EXPECT_EQ(le_at<std::uint64_t>(offsets[i]->content, 9), std::get<2>(groups[i])) << i;
  }
}

// Conformance example TenMessages, the same features: log times out of order, as written.
TEST(McapWriter, TenMessagesAsTheConformanceExample) {
  const File f = parse(example_file(
      conformance(), {{0, 0}, {2, 2}, {1, 1}, {3, 3}, {3, 3}, {5, 5}, {4, 4}, {7, 7}, {8, 8}, {9, 9}}, 0));
  const FooterNumbers n = numbers(f);
  EXPECT_EQ(n.data_section_crc, 2749581515u);
  EXPECT_EQ(n.summary_start, 683u);
  EXPECT_EQ(n.summary_offset_start, 912u);
  EXPECT_EQ(n.summary_crc, 2261599816u);
}

// zstd chunks: the chunk's records decompress to exactly the stored file's, with their CRC, and
// the indexes point at the chunk and its message indexes.
TEST(McapWriter, ZstdChunksHoldTheSameRecords) {
  WriterOptions zstd = conformance();
  zstd.compression = Compression::kZstd;
  zstd.zstd_level = 1;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> times;
  for (std::uint64_t t = 0; t < 500; ++t) times.emplace_back(t * 50'000'000, t * 50'000'000);
  const File stored = parse(example_file(conformance(), times, 0));
  const File packed = parse(example_file(zstd, times, 0));
  // The default, zstd's fast level -1, packs them too, if less tightly.
  WriterOptions fast = conformance();
  fast.compression = Compression::kZstd;
  const File fast_packed = parse(example_file(fast, times, 0));
  EXPECT_LT(le_at<std::uint64_t>(fast_packed.first(0x06).content, 36), le_at<std::uint64_t>(stored.first(0x06).content, 16) / 3);
  const std::string& plain_chunk = stored.first(0x06).content;
  const std::string& chunk = packed.first(0x06).content;
  const auto uncompressed_size = le_at<std::uint64_t>(chunk, 16);
  const auto uncompressed_crc = le_at<std::uint32_t>(chunk, 24);
  ASSERT_EQ(le_at<std::uint32_t>(chunk, 28), 4u);
  EXPECT_EQ(chunk.substr(32, 4), "zstd");
  const auto size = le_at<std::uint64_t>(chunk, 36);
  const std::string compressed = chunk.substr(44, size);
  EXPECT_LT(compressed.size(), uncompressed_size / 4);  // 500 alike messages pack well
  std::string records(uncompressed_size, '\0');
  const std::size_t n = ZSTD_decompress(records.data(), records.size(), compressed.data(), compressed.size());
  ASSERT_FALSE(ZSTD_isError(n));
  ASSERT_EQ(n, uncompressed_size);
  EXPECT_EQ(crc32(records), uncompressed_crc);
  EXPECT_EQ(records, plain_chunk.substr(40));  // the stored chunk's records field
  // The chunk index names the chunk and the message index where they are.
  const Record& index = packed.first(0x08);
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 16), packed.first(0x06).offset);
  EXPECT_EQ(le_at<std::uint64_t>(index.content, 38), packed.first(0x07).offset);
  // The data end's CRC covers every byte before it; the message index lists all 500.
  EXPECT_EQ(le_at<std::uint32_t>(packed.first(0x0F).content, 0),
            crc32(std::string_view(packed.bytes).substr(0, packed.first(0x0F).offset)));
  EXPECT_EQ(le_at<std::uint32_t>(packed.first(0x07).content, 2), 500u * 16);
  // Statistics: 500 messages from 0 to 24.95 s.
  const Record& stats = packed.first(0x0B);
  EXPECT_EQ(le_at<std::uint64_t>(stats.content, 0), 500u);
  EXPECT_EQ(le_at<std::uint64_t>(stats.content, 34), 499ull * 50'000'000);
}

TEST(McapWriter, ChunksCloseAtTheirSize) {
  WriterOptions small = conformance();
  small.chunk_bytes = 1000;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> times(100, {1, 1});
  const File f = parse(example_file(small, times, 0));
  const std::size_t chunks = f.each(0x06).size();
  EXPECT_GE(chunks, 3u);
  EXPECT_EQ(f.each(0x08).size(), chunks);  // one chunk index each
  EXPECT_EQ(f.each(0x07).size(), chunks);  // one channel: one message index each
  std::uint64_t listed = 0;
  for (const Record* i : f.each(0x07)) listed += le_at<std::uint32_t>(i->content, 2) / 16;
  EXPECT_EQ(listed, 100u);
}

TEST(McapWriter, UnknownIdsAreRefused) {
  std::ostringstream out;
  Writer w(out, conformance());
  EXPECT_THROW(w.add_channel({1, "t", "cdr", {}}), std::invalid_argument);  // no schema 1 yet
  EXPECT_THROW(w.write({1, 0, 0, 0, "x"}), std::invalid_argument);          // no channel 1
  const std::uint16_t ch = w.add_channel({0, "t", "json", {}});             // schemaless is fine
  w.write({ch, 0, 0, 0, "{}"});
  w.close();
  EXPECT_THROW(w.write({ch, 0, 0, 0, "{}"}), std::logic_error);
}

}  // namespace
}  // namespace erc::mcap
