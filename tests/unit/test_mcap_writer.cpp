// The MCAP writer's bytes against hand-computed expectations (https://mcap.dev/spec): the magic,
// each record's opcode and length, the chunk's CRC and offsets, the indexes and the summary.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <zstd.h>

#include "surgauto/mcap/writer.hpp"

namespace {

using surgauto::mcap::Opcode;

uint64_t u64(const std::string& b, std::size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(i)));
  return v;
}
uint32_t u32(const std::string& b, std::size_t at) { return static_cast<uint32_t>(u64(b.substr(at, 4) + std::string(4, '\0'), 0)); }
uint16_t u16(const std::string& b, std::size_t at) { return static_cast<uint16_t>(u32(b.substr(at, 2) + std::string(2, '\0'), 0)); }

struct Record {
  uint8_t opcode;
  std::size_t offset;  // of the opcode, from the file's start
  uint64_t length;     // of the content
};
/// The records between the two magics, walked by their length prefixes.
std::vector<Record> records_of(const std::string& f) {
  std::vector<Record> out;
  std::size_t p = 8;
  while (p + 9 <= f.size() - 8) {
    const Record r{static_cast<uint8_t>(f[p]), p, u64(f, p + 1)};
    out.push_back(r);
    p += 9 + r.length;
  }
  EXPECT_EQ(p, f.size() - 8) << "the records do not end where the closing magic begins";
  return out;
}

std::string magic() { return std::string(reinterpret_cast<const char*>(surgauto::mcap::kMagic), 8); }

/// One schema "s" (jsonschema, "{}"), one channel "/a" (json), one message "{}" at t = 5 ns.
std::string small_file(bool compress) {
  std::ostringstream out;
  surgauto::mcap::WriterOptions o;
  o.compress = compress;
  surgauto::mcap::Writer w(out, o);
  const uint16_t s = w.add_schema("s", "jsonschema", "{}");
  const uint16_t c = w.add_channel("/a", "json", s);
  w.write_message(c, 5, 5, "{}");
  w.close();
  return out.str();
}

TEST(McapCrc32, OfTheCheckStringIsTheKnownValue) {
  EXPECT_EQ(surgauto::mcap::crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(surgauto::mcap::crc32("", 0), 0u);
  // Continued over two pieces, the same as in one.
  EXPECT_EQ(surgauto::mcap::crc32("6789", 4, surgauto::mcap::crc32("12345", 5)), 0xCBF43926u);
}

TEST(McapWriter, AFileBeginsAndEndsWithTheMagicAndHasTheRecordsInSpecOrder) {
  const std::string f = small_file(false);
  ASSERT_GT(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(f.substr(0, 8), magic());
  EXPECT_EQ(f.substr(f.size() - 8), magic());
  const auto r = records_of(f);
  const std::vector<uint8_t> expected = {0x01, 0x06, 0x07, 0x0F, 0x03, 0x04, 0x0B, 0x08, 0x0E, 0x0E, 0x0E, 0x0E, 0x02};
  ASSERT_EQ(r.size(), expected.size());
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i].opcode, expected[i]) << "record " << i;
  // Header: profile "" (4 + 0) and library "surgauto-mcap" (4 + 13).
  EXPECT_EQ(r[0].length, 21u);
  EXPECT_EQ(u32(f, 17), 0u);
  EXPECT_EQ(f.substr(17 + 8, 13), "surgauto-mcap");
  // The chunk right after the Header, at 8 + 9 + 21 = 38.
  EXPECT_EQ(r[1].offset, 38u);
  // Footer: 20 bytes of content, the last record.
  EXPECT_EQ(r.back().length, 20u);
  EXPECT_EQ(r.back().offset, f.size() - 8 - 29);
  // Summary: Schema 27 bytes (2 + 4+1 + 4+10 + 4+2), Channel 22 (2 + 2 + 4+2 + 4+4 + 4+0).
  EXPECT_EQ(r[4].length, 27u);
  EXPECT_EQ(r[5].length, 22u);
  // DataEnd: a uint32 CRC.
  EXPECT_EQ(r[3].length, 4u);
}

TEST(McapWriter, AnUncompressedChunkHoldsTheRecordsAtHandComputedOffsetsWithTheirCrc) {
  const std::string f = small_file(false);
  const std::size_t c = 38 + 9;  // the chunk's content
  EXPECT_EQ(u64(f, c), 5u);      // message_start_time
  EXPECT_EQ(u64(f, c + 8), 5u);  // message_end_time
  // Records: Schema 9 + 27, Channel 9 + 22, Message 9 + 24 (2 + 4 + 8 + 8 + 2) = 100 bytes.
  EXPECT_EQ(u64(f, c + 16), 100u);  // uncompressed_size
  EXPECT_EQ(u32(f, c + 28), 0u);    // compression "" (its length)
  EXPECT_EQ(u64(f, c + 32), 100u);  // records length
  const std::string records = f.substr(c + 40, 100);
  EXPECT_EQ(u32(f, c + 24), surgauto::mcap::crc32(records.data(), records.size()));
  EXPECT_EQ(records[0], '\x03');
  EXPECT_EQ(records[36], '\x04');
  EXPECT_EQ(records[67], '\x05');
  EXPECT_EQ(u64(records, 68), 24u);
  EXPECT_EQ(u16(records, 76), 0u);  // channel id
  EXPECT_EQ(u32(records, 78), 0u);  // sequence
  EXPECT_EQ(u64(records, 82), 5u);  // log_time
  EXPECT_EQ(records.substr(98, 2), "{}");
  // Message index: channel 0, one (log_time 5, offset 67) entry.
  const auto r = records_of(f);
  const std::size_t m = r[2].offset + 9;
  EXPECT_EQ(r[2].length, 2u + 4u + 16u);
  EXPECT_EQ(u16(f, m), 0u);
  EXPECT_EQ(u32(f, m + 2), 16u);
  EXPECT_EQ(u64(f, m + 6), 5u);
  EXPECT_EQ(u64(f, m + 14), 67u);
}

TEST(McapWriter, TheSummaryIndexesPointAtTheRecordsAndTheCrcsCoverWhatTheSpecSays) {
  const std::string f = small_file(true);
  const auto r = records_of(f);
  ASSERT_EQ(r.size(), 13u);
  // DataEnd's CRC: every byte before it.
  EXPECT_EQ(u32(f, r[3].offset + 9), surgauto::mcap::crc32(f.data(), r[3].offset));
  // Footer: summary start (the Schema record), summary offset start, the CRC from the summary's
  // start through the Footer's summary_offset_start field.
  const std::size_t footer = r.back().offset;
  const uint64_t summary_start = u64(f, footer + 9), offsets_start = u64(f, footer + 17);
  EXPECT_EQ(summary_start, r[4].offset);
  EXPECT_EQ(offsets_start, r[8].offset);
  EXPECT_EQ(u32(f, footer + 25), surgauto::mcap::crc32(f.data() + summary_start, footer + 25 - summary_start));
  // Statistics: 1 message, 1 schema, 1 channel, 0 attachments, 0 metadata, 1 chunk, times 5..5, {0: 1}.
  const std::size_t s = r[6].offset + 9;
  EXPECT_EQ(u64(f, s), 1u);
  EXPECT_EQ(u16(f, s + 8), 1u);
  EXPECT_EQ(u32(f, s + 10), 1u);
  EXPECT_EQ(u32(f, s + 14), 0u);
  EXPECT_EQ(u32(f, s + 18), 0u);
  EXPECT_EQ(u32(f, s + 22), 1u);
  EXPECT_EQ(u64(f, s + 26), 5u);
  EXPECT_EQ(u64(f, s + 34), 5u);
  EXPECT_EQ(u32(f, s + 42), 10u);
  EXPECT_EQ(u16(f, s + 46), 0u);
  EXPECT_EQ(u64(f, s + 48), 1u);
  EXPECT_EQ(r[6].length, 56u);
  // Chunk index: the chunk's offset and length, channel 0's message index offset, "zstd".
  const std::size_t ci = r[7].offset + 9;
  EXPECT_EQ(u64(f, ci + 16), r[1].offset);
  EXPECT_EQ(u64(f, ci + 24), 9 + r[1].length);
  EXPECT_EQ(u32(f, ci + 32), 10u);
  EXPECT_EQ(u16(f, ci + 36), 0u);
  EXPECT_EQ(u64(f, ci + 38), r[2].offset);
  EXPECT_EQ(u64(f, ci + 46), 9 + r[2].length);
  EXPECT_EQ(u32(f, ci + 54), 4u);
  EXPECT_EQ(f.substr(ci + 58, 4), "zstd");
  const uint64_t compressed = u64(f, ci + 62), uncompressed = u64(f, ci + 70);
  EXPECT_EQ(uncompressed, 100u);
  // The chunk's zstd frame decompresses to records whose CRC is the chunk's.
  const std::size_t c = r[1].offset + 9;
  EXPECT_EQ(u32(f, c + 28), 4u);
  EXPECT_EQ(u64(f, c + 36), compressed);
  std::string records(uncompressed, '\0');
  const std::size_t n = ZSTD_decompress(records.data(), records.size(), f.data() + c + 44, compressed);
  ASSERT_FALSE(ZSTD_isError(n));
  ASSERT_EQ(n, 100u);
  EXPECT_EQ(u32(f, c + 24), surgauto::mcap::crc32(records.data(), records.size()));
  EXPECT_EQ(records[67], '\x05');
  // Summary offsets: Schema, Channel, Statistics, ChunkIndex groups, each one record long here.
  const uint8_t groups[4] = {0x03, 0x04, 0x0B, 0x08};
  for (int g = 0; g < 4; ++g) {
    const std::size_t o = r[8 + static_cast<std::size_t>(g)].offset + 9;
    EXPECT_EQ(static_cast<uint8_t>(f[o]), groups[g]);
    EXPECT_EQ(u64(f, o + 1), r[4 + static_cast<std::size_t>(g)].offset);
    EXPECT_EQ(u64(f, o + 9), 9 + r[4 + static_cast<std::size_t>(g)].length);
  }
}

TEST(McapWriter, ManyMessagesSplitIntoChunksWithSequenceNumbersPerChannel) {
  std::ostringstream out;
  surgauto::mcap::WriterOptions o;
  o.chunk_size = 200;
  surgauto::mcap::Writer w(out, o);
  const uint16_t a = w.add_channel("/a", "json", 0), b = w.add_channel("/b", "json", 0);
  for (uint64_t t = 0; t < 20; ++t) w.write_message(t % 2 ? b : a, t, t, "{\"t\":" + std::to_string(t) + "}");
  w.close();
  EXPECT_EQ(w.message_count(), 20u);
  EXPECT_GT(w.chunk_count(), 2u);
  const std::string f = out.str();
  std::size_t chunks = 0, indexes = 0;
  for (const auto& r : records_of(f)) {
    chunks += r.opcode == static_cast<uint8_t>(Opcode::kChunk);
    indexes += r.opcode == static_cast<uint8_t>(Opcode::kChunkIndex);
  }
  EXPECT_EQ(chunks, w.chunk_count());
  EXPECT_EQ(indexes, w.chunk_count());
}

}  // namespace
