#pragma once
/// @file mcap_writer.hpp
/// An MCAP writer (format of the MCAP specification, major version 0, website/docs/spec/index.md of
/// foxglove/mcap): the data section in uncompressed chunks, each followed by the message indexes of its
/// channels, then a summary section (schemas, channels, chunk indexes, statistics), summary offsets, the
/// footer. Readers such as Foxglove and @mcap/core's McapIndexedReader can then seek by time and topic.
/// The CRC fields are filled (chunk, data section, summary), so a reader can check them.
///
/// The same calls give the same bytes: there is no clock and no version string in the file.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/io/out_file.hpp"

namespace tandem::io::mcap {

/// The 8 bytes that open and close every MCAP file: 0x89 "MCAP" '0' '\r' '\n'.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

/// CRC-32 as MCAP (and zlib, PNG, gzip) use it: polynomial 0x04C11DB7 reflected, initial and final value
/// 0xFFFFFFFF. Continues from crc, the CRC of the bytes before data (0 for none): crc32(b, crc32(a)) is the
/// CRC of a followed by b.
std::uint32_t crc32(std::string_view data, std::uint32_t crc = 0);
/// The CRC-32 of a followed by b from crc32(a), crc32(b) and b's length, without reading the bytes again: the
/// writer computes each chunk's CRC once and derives the data section's from it.
std::uint32_t crc32_combine(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t length_b);

/// The records, appended to out as opcode (1 byte), content length (u64) and content, little-endian.
/// Exposed for the tests of the layout; the Writer below is what a user needs.
namespace record {
enum Opcode : std::uint8_t {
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
void header(std::string& out, std::string_view profile, std::string_view library);
void footer(std::string& out, std::uint64_t summary_start, std::uint64_t summary_offset_start, std::uint32_t summary_crc);
void schema(std::string& out, std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data);
void channel(std::string& out, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
             std::string_view message_encoding, const std::vector<std::pair<std::string, std::string>>& metadata);
void message(std::string& out, std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, std::string_view data);
/// records: the chunk's records, uncompressed.
void chunk(std::string& out, std::uint64_t start_time, std::uint64_t end_time, std::string_view records);
/// The chunk record without its records: every field up to the records' u64 length, with their CRC given.
void chunk_prefix(std::string& out, std::uint64_t start_time, std::uint64_t end_time, std::uint64_t records_size,
                  std::uint32_t records_crc);
/// entries: (log_time, offset of the message record from the start of the chunk's records).
void message_index(std::string& out, std::uint16_t channel_id,
                   const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
struct ChunkIndex {
  std::uint64_t start_time{0}, end_time{0};
  std::uint64_t chunk_start_offset{0}, chunk_length{0};
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length{0};
  std::uint64_t records_size{0};  ///< compressed and uncompressed size alike: no compression
};
void chunk_index(std::string& out, const ChunkIndex& c);
struct Statistics {
  std::uint64_t message_count{0};
  std::uint16_t schema_count{0};
  std::uint32_t channel_count{0};
  std::uint32_t chunk_count{0};
  std::uint64_t start_time{0}, end_time{0};
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
void statistics(std::string& out, const Statistics& s);
void summary_offset(std::string& out, std::uint8_t group_opcode, std::uint64_t group_start, std::uint64_t group_length);
void data_end(std::string& out, std::uint32_t data_section_crc);
}  // namespace record

class Writer {
 public:
  struct Options {
    std::string profile;              ///< the Header's profile ("" : none of the well-known ones)
    std::string library{"tandem"};    ///< the Header's library
    std::size_t chunk_bytes{1 << 20}; ///< a chunk is closed once its records reach this size
  };
  /// Creates (truncating) path and writes the magic and the Header. Throws std::runtime_error naming the file.
  Writer(const std::filesystem::path& path, const Options& options);
  explicit Writer(const std::filesystem::path& path) : Writer(path, Options{}) {}
  /// Finishes the file like close() if that was not called; an error here is not reported.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema (ids from 1, in order); its record goes into the current chunk and the summary.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Adds a channel (ids from 1, in order) on a schema added before (0: none). Throws std::invalid_argument
  /// for an unknown schema id.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding);
  /// One message; publish_time = log_time, sequence = number of earlier messages on the channel. Throws
  /// std::invalid_argument for an unknown channel, std::runtime_error (naming the file) when a write fails.
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::string_view data);
  /// Closes the current chunk (if it holds anything) and writes everything out to the OS.
  void flush();
  /// flush(), then the Data End, the summary, the summary offsets, the Footer and the magic; checked.
  /// Idempotent. Throws std::runtime_error naming the file.
  void close();

  const std::filesystem::path& path() const { return file_.path(); }
  std::uint64_t bytes_written() const { return pos_; }
  std::uint64_t message_count() const { return stats_.message_count; }

 private:
  void emit(std::string_view bytes);  // to the file, counted in pos_ and the data section's CRC
  void end_chunk();

  OutFile file_;
  Options options_;
  std::uint64_t pos_{0};
  std::uint32_t data_crc_{0};
  bool closed_{false};
  std::string summary_schemas_, summary_channels_;
  std::vector<std::uint32_t> sequence_;  // per channel id - 1
  // The open chunk.
  std::string chunk_records_;
  std::uint64_t chunk_start_{0}, chunk_end_{0};
  bool chunk_has_messages_{false};
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_entries_;
  std::vector<record::ChunkIndex> chunk_indexes_;
  record::Statistics stats_;
  std::string scratch_;
};

}  // namespace tandem::io::mcap
