#include "surgauto/mcap/writer.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>

#include <zstd.h>

namespace surgauto::mcap {
namespace {

// Little-endian primitives of the specification's record fields.
void put_u8(std::string& out, uint8_t v) { out += static_cast<char>(v); }
void put_u16(std::string& out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void put_u64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
/// String and Bytes with a uint32 length prefix.
void put_string(std::string& out, const std::string& s) {
  if (s.size() > UINT32_MAX) throw std::runtime_error("mcap: a string longer than 4 GiB");
  put_u32(out, static_cast<uint32_t>(s.size()));
  out += s;
}
/// <opcode><uint64 content length><content>
std::string record(Opcode op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  put_u8(r, static_cast<uint8_t>(op));
  put_u64(r, content.size());
  r += content;
  return r;
}

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}

}  // namespace

uint32_t crc32(const void* data, std::size_t size, uint32_t crc) noexcept {
  static const std::array<uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Writer::Writer(std::ostream& out, WriterOptions options) : out_(out), options_(std::move(options)) {
  emit(std::string(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  emit(record(Opcode::kHeader, header));
}

Writer::~Writer() {
  if (!closed_) {
    try {
      close();
    } catch (...) {  // a destructor does not throw; call close() to see the error
    }
  }
}

void Writer::emit(const std::string& bytes) {
  if (!out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw std::runtime_error("mcap: cannot write the output stream");
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (closed_) throw std::runtime_error("mcap: add_schema after close");
  if (schema_count_ == UINT16_MAX) throw std::runtime_error("mcap: too many schemas");
  const uint16_t id = ++schema_count_;  // 0 means "no schema"
  std::string c;
  put_u16(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_string(c, data);
  const std::string r = record(Opcode::kSchema, c);
  chunk_ += r;
  schema_records_ += r;
  return id;
}

uint16_t Writer::add_channel(const std::string& topic, const std::string& message_encoding, uint16_t schema_id,
                             const std::map<std::string, std::string>& metadata) {
  if (closed_) throw std::runtime_error("mcap: add_channel after close");
  if (schema_id > schema_count_) throw std::runtime_error("mcap: channel '" + topic + "' names an unknown schema");
  if (channel_count_ == UINT16_MAX) throw std::runtime_error("mcap: too many channels");
  const uint16_t id = channel_count_++;
  std::string c;
  put_u16(c, id);
  put_u16(c, schema_id);
  put_string(c, topic);
  put_string(c, message_encoding);
  std::string map;  // Map<String, String>: uint32 byte length, then key, value pairs
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_string(c, map);
  const std::string r = record(Opcode::kChannel, c);
  chunk_ += r;
  channel_records_ += r;
  channel_messages_.push_back(0);
  return id;
}

void Writer::write_message(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const std::string& data) {
  if (closed_) throw std::runtime_error("mcap: write_message after close");
  if (channel_id >= channel_count_) throw std::runtime_error("mcap: message on an unknown channel");
  uint64_t& sequence = channel_messages_[channel_id];
  if (sequence > UINT32_MAX) throw std::runtime_error("mcap: more than 2^32 messages on one channel");
  std::string c;
  c.reserve(22 + data.size());
  put_u16(c, channel_id);
  put_u32(c, static_cast<uint32_t>(sequence));
  put_u64(c, log_time);
  put_u64(c, publish_time);
  c += data;
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += record(Opcode::kMessage, c);
  ++sequence;
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time;
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (message_count_ == 0) start_time_ = end_time_ = log_time;
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::string compressed;
  const std::string* records = &chunk_;
  if (options_.compress) {
    compressed.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    records = &compressed;
  }
  ChunkIndexEntry e{};
  e.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  e.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  e.chunk_offset = offset_;
  e.compressed_size = records->size();
  e.uncompressed_size = chunk_.size();
  std::string c;
  c.reserve(40 + records->size());
  put_u64(c, e.start_time);
  put_u64(c, e.end_time);
  put_u64(c, e.uncompressed_size);
  put_u32(c, crc32(chunk_.data(), chunk_.size()));
  put_string(c, options_.compress ? "zstd" : "");
  put_u64(c, records->size());  // records: uint64 length prefix
  c += *records;
  const std::string r = record(Opcode::kChunk, c);
  e.chunk_length = r.size();
  emit(r);
  // One MessageIndex per channel with messages in the chunk, entries in log-time order.
  const uint64_t index_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string m;
    put_u16(m, channel);
    put_u32(m, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, off] : entries) {
      put_u64(m, time);
      put_u64(m, off);
    }
    e.message_index_offsets[channel] = offset_;
    emit(record(Opcode::kMessageIndex, m));
  }
  e.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(e));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::close() {
  if (closed_) return;
  flush_chunk();
  closed_ = true;
  {
    std::string c;
    put_u32(c, data_crc_);
    emit(record(Opcode::kDataEnd, c));
  }
  const uint64_t summary_start = offset_;
  uint32_t summary_crc = 0;
  std::string offsets;  // SummaryOffset records, one per group
  auto group = [&](Opcode op, const std::string& bytes) {
    if (bytes.empty()) return;
    std::string c;
    put_u8(c, static_cast<uint8_t>(op));
    put_u64(c, offset_);
    put_u64(c, bytes.size());
    offsets += record(Opcode::kSummaryOffset, c);
    summary_crc = crc32(bytes.data(), bytes.size(), summary_crc);
    emit(bytes);
  };
  group(Opcode::kSchema, schema_records_);
  group(Opcode::kChannel, channel_records_);
  {
    std::string c;
    put_u64(c, message_count_);
    put_u16(c, schema_count_);
    put_u32(c, channel_count_);
    put_u32(c, 0);  // attachments
    put_u32(c, 0);  // metadata
    put_u32(c, static_cast<uint32_t>(chunk_indexes_.size()));
    put_u64(c, start_time_);
    put_u64(c, end_time_);
    std::string counts;  // Map<uint16, uint64>
    for (std::size_t id = 0; id < channel_messages_.size(); ++id) {
      put_u16(counts, static_cast<uint16_t>(id));
      put_u64(counts, channel_messages_[id]);
    }
    put_string(c, counts);
    group(Opcode::kStatistics, record(Opcode::kStatistics, c));
  }
  {
    std::string all;
    for (const auto& e : chunk_indexes_) {
      std::string c;
      put_u64(c, e.start_time);
      put_u64(c, e.end_time);
      put_u64(c, e.chunk_offset);
      put_u64(c, e.chunk_length);
      std::string map;  // Map<uint16, uint64>
      for (const auto& [channel, off] : e.message_index_offsets) {
        put_u16(map, channel);
        put_u64(map, off);
      }
      put_string(c, map);
      put_u64(c, e.message_index_length);
      put_string(c, options_.compress ? "zstd" : "");
      put_u64(c, e.compressed_size);
      put_u64(c, e.uncompressed_size);
      all += record(Opcode::kChunkIndex, c);
    }
    group(Opcode::kChunkIndex, all);
  }
  const uint64_t summary_offset_start = offset_;
  summary_crc = crc32(offsets.data(), offsets.size(), summary_crc);
  emit(offsets);
  // Footer: its CRC covers the summary, the summary offsets and the Footer up to this field.
  std::string footer_head;
  put_u8(footer_head, static_cast<uint8_t>(Opcode::kFooter));
  put_u64(footer_head, 20);
  put_u64(footer_head, summary_start);
  put_u64(footer_head, summary_offset_start);
  summary_crc = crc32(footer_head.data(), footer_head.size(), summary_crc);
  put_u32(footer_head, summary_crc);
  emit(footer_head);
  emit(std::string(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  out_.flush();
  if (!out_) throw std::runtime_error("mcap: cannot write the output stream");
}

}  // namespace surgauto::mcap
