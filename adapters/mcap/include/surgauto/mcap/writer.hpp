#pragma once
// An MCAP file writer (https://mcap.dev/spec, major version 0): the magic, a Header, the data
// section with Schema, Channel and Message records in zstd-compressed Chunks (CRC32 of each
// chunk's uncompressed records), a MessageIndex record per channel after each chunk, DataEnd with
// the data section's CRC, and a Summary section (Schema, Channel, Statistics, ChunkIndex groups)
// with a SummaryOffset record per group, so that an indexed reader can seek. Little-endian.
//
// Set-up and export code (allocates, may throw std::runtime_error on a failed stream or misuse);
// nothing here is for a real-time loop.
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace surgauto::mcap {

/// Record opcodes of the specification.
enum class Opcode : uint8_t {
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

/// The 8 bytes an MCAP file begins and ends with: 0x89 "MCAP0\r\n".
inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF), the one
/// MCAP uses; `crc` is a previous result to continue from (0 to start).
uint32_t crc32(const void* data, std::size_t size, uint32_t crc = 0) noexcept;

struct WriterOptions {
  std::string profile;                         ///< Header profile ("" : none)
  std::string library = "surgauto-mcap";       ///< Header library
  std::size_t chunk_size = std::size_t{1} << 20;  ///< a chunk is closed once its records reach this many bytes
  int zstd_level = 3;                          ///< compression level of the chunks
  bool compress = true;                        ///< false: chunks hold their records uncompressed ("")
};

/// Writes one MCAP file to a stream. Add schemas and channels, then messages, then close().
/// Schema and Channel records go into the chunk that is open when they are added (and into the
/// summary); messages may come in any time order (the chunk and message indexes hold their range).
class Writer {
 public:
  /// Writes the magic and the Header at once.
  Writer(std::ostream& out, WriterOptions options = {});
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();

  /// A schema; returns its id (1, 2, ...). encoding: e.g. "jsonschema".
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel; returns its id (0, 1, ...). schema_id 0: no schema.
  uint16_t add_channel(const std::string& topic, const std::string& message_encoding, uint16_t schema_id,
                       const std::map<std::string, std::string>& metadata = {});
  /// One message; its sequence number is the channel's count of messages so far.
  void write_message(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const std::string& data);
  /// Closes the last chunk and writes DataEnd, the summary, the summary offsets, the Footer and
  /// the magic. Called by the destructor if not called before (where errors are swallowed).
  void close();

  uint64_t message_count() const noexcept { return message_count_; }
  uint32_t chunk_count() const noexcept { return static_cast<uint32_t>(chunk_indexes_.size()); }

 private:
  struct ChunkIndexEntry {
    uint64_t start_time, end_time, chunk_offset, chunk_length, message_index_length, compressed_size, uncompressed_size;
    std::map<uint16_t, uint64_t> message_index_offsets;
  };
  void emit(const std::string& bytes);  // to the file, counted in the offset and the data CRC
  void flush_chunk();

  std::ostream& out_;
  WriterOptions options_;
  uint64_t offset_ = 0;      // bytes written so far
  uint32_t data_crc_ = 0;    // CRC of every byte written before DataEnd
  bool closed_ = false;
  std::string schema_records_, channel_records_;  // for the summary
  uint16_t schema_count_ = 0;
  uint16_t channel_count_ = 0;
  std::vector<uint64_t> channel_messages_;        // per channel id: messages written
  // The open chunk: its records, their time range, and per channel (log_time, offset) pairs.
  std::string chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
};

}  // namespace surgauto::mcap
