// MCAP records and the chunked, indexed writer (layout: the MCAP specification, website/docs/spec/index.md of
// foxglove/mcap). Integers little-endian; strings and byte arrays with a u32 length, maps and arrays with a u32
// byte length, a chunk's records with a u64 length.
#include "tandem/io/mcap_writer.hpp"

#include <stdexcept>

namespace tandem::io::mcap {

namespace {

template <class U>
void put_le(std::string& out, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void u16(std::string& out, std::uint16_t v) { put_le(out, v); }
void u32(std::string& out, std::uint32_t v) { put_le(out, v); }
void u64(std::string& out, std::uint64_t v) { put_le(out, v); }
void u32_length(std::string& out, std::size_t n) {
  if (n > 0xFFFFFFFFu) throw std::length_error("MCAP field of " + std::to_string(n) + " bytes: at most 4 GiB - 1");
  u32(out, static_cast<std::uint32_t>(n));
}
void str(std::string& out, std::string_view s) {
  u32_length(out, s.size());
  out.append(s);
}

/// Starts a record: the opcode and a length to be patched by end_record() once the content is written.
std::size_t begin_record(std::string& out, std::uint8_t op) {
  u8(out, op);
  const std::size_t at = out.size();
  u64(out, 0);
  return at;
}
void end_record(std::string& out, std::size_t at) {
  std::uint64_t len = out.size() - at - 8;
  for (std::size_t i = 0; i < 8; ++i, len >>= 8) out[at + i] = static_cast<char>(len & 0xFFu);
}

void u16_u64_map(std::string& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  u32_length(out, m.size() * 10);
  for (const auto& [k, v] : m) {
    u16(out, k);
    u64(out, v);
  }
}

}  // namespace

namespace record {

void header(std::string& out, std::string_view profile, std::string_view library) {
  const std::size_t at = begin_record(out, kHeader);
  str(out, profile);
  str(out, library);
  end_record(out, at);
}

void footer(std::string& out, std::uint64_t summary_start, std::uint64_t summary_offset_start, std::uint32_t summary_crc) {
  const std::size_t at = begin_record(out, kFooter);
  u64(out, summary_start);
  u64(out, summary_offset_start);
  u32(out, summary_crc);
  end_record(out, at);
}

void schema(std::string& out, std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  const std::size_t at = begin_record(out, kSchema);
  u16(out, id);
  str(out, name);
  str(out, encoding);
  str(out, data);
  end_record(out, at);
}

void channel(std::string& out, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
             std::string_view message_encoding, const std::vector<std::pair<std::string, std::string>>& metadata) {
  const std::size_t at = begin_record(out, kChannel);
  u16(out, id);
  u16(out, schema_id);
  str(out, topic);
  str(out, message_encoding);
  std::size_t bytes = 0;
  for (const auto& [k, v] : metadata) bytes += 8 + k.size() + v.size();
  u32_length(out, bytes);
  for (const auto& [k, v] : metadata) {
    str(out, k);
    str(out, v);
  }
  end_record(out, at);
}

void message(std::string& out, std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, std::string_view data) {
  u8(out, kMessage);
  u64(out, 2 + 4 + 8 + 8 + data.size());
  u16(out, channel_id);
  u32(out, sequence);
  u64(out, log_time);
  u64(out, publish_time);
  out.append(data);
}

void chunk_prefix(std::string& out, std::uint64_t start_time, std::uint64_t end_time, std::uint64_t records_size,
                  std::uint32_t records_crc) {
  u8(out, kChunk);
  u64(out, 8 + 8 + 8 + 4 + 4 + 8 + records_size);
  u64(out, start_time);
  u64(out, end_time);
  u64(out, records_size);  // uncompressed size
  u32(out, records_crc);
  str(out, "");  // no compression
  u64(out, records_size);
}

void chunk(std::string& out, std::uint64_t start_time, std::uint64_t end_time, std::string_view records) {
  chunk_prefix(out, start_time, end_time, records.size(), crc32(records));
  out.append(records);
}

void message_index(std::string& out, std::uint16_t channel_id,
                   const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  u8(out, kMessageIndex);
  u64(out, 2 + 4 + 16 * entries.size());
  u16(out, channel_id);
  u32_length(out, 16 * entries.size());
  for (const auto& [t, offset] : entries) {
    u64(out, t);
    u64(out, offset);
  }
}

void chunk_index(std::string& out, const ChunkIndex& c) {
  const std::size_t at = begin_record(out, kChunkIndex);
  u64(out, c.start_time);
  u64(out, c.end_time);
  u64(out, c.chunk_start_offset);
  u64(out, c.chunk_length);
  u16_u64_map(out, c.message_index_offsets);
  u64(out, c.message_index_length);
  str(out, "");
  u64(out, c.records_size);
  u64(out, c.records_size);
  end_record(out, at);
}

void statistics(std::string& out, const Statistics& s) {
  const std::size_t at = begin_record(out, kStatistics);
  u64(out, s.message_count);
  u16(out, s.schema_count);
  u32(out, s.channel_count);
  u32(out, 0);  // attachments
  u32(out, 0);  // metadata
  u32(out, s.chunk_count);
  u64(out, s.start_time);
  u64(out, s.end_time);
  u16_u64_map(out, s.channel_message_counts);
  end_record(out, at);
}

void summary_offset(std::string& out, std::uint8_t group_opcode, std::uint64_t group_start, std::uint64_t group_length) {
  u8(out, kSummaryOffset);
  u64(out, 1 + 8 + 8);
  u8(out, group_opcode);
  u64(out, group_start);
  u64(out, group_length);
}

void data_end(std::string& out, std::uint32_t data_section_crc) {
  u8(out, kDataEnd);
  u64(out, 4);
  u32(out, data_section_crc);
}

}  // namespace record

Writer::Writer(const std::filesystem::path& path, const Options& options)
    : file_(path, OutFile::Mode::kTruncate), options_(options) {
  chunk_records_.reserve(options_.chunk_bytes + 64 * 1024);
  scratch_.append(kMagic);
  record::header(scratch_, options_.profile, options_.library);
  emit(scratch_);
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception&) {
    // Reported to whoever called flush() or close() before; a file without its summary is still readable in order.
  }
}

void Writer::emit(std::string_view bytes) {
  data_crc_ = crc32(bytes, data_crc_);
  pos_ += bytes.size();
  file_.write(bytes);
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (stats_.schema_count == 0xFFFFu) throw std::length_error("MCAP file '" + path().string() + "': too many schemas");
  const auto id = static_cast<std::uint16_t>(++stats_.schema_count);
  record::schema(chunk_records_, id, name, encoding, data);
  record::schema(summary_schemas_, id, name, encoding, data);
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding) {
  if (schema_id > stats_.schema_count)
    throw std::invalid_argument("MCAP channel '" + std::string(topic) + "': unknown schema id " + std::to_string(schema_id));
  if (stats_.channel_count == 0xFFFFu) throw std::length_error("MCAP file '" + path().string() + "': too many channels");
  const auto id = static_cast<std::uint16_t>(++stats_.channel_count);
  record::channel(chunk_records_, id, schema_id, topic, message_encoding, {});
  record::channel(summary_channels_, id, schema_id, topic, message_encoding, {});
  sequence_.push_back(0);
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::string_view data) {
  if (channel_id == 0 || channel_id > sequence_.size())
    throw std::invalid_argument("MCAP message on unknown channel id " + std::to_string(channel_id));
  if (closed_) throw std::logic_error("MCAP file '" + path().string() + "': message after close()");
  chunk_index_entries_[channel_id].emplace_back(log_time, chunk_records_.size());
  record::message(chunk_records_, channel_id, sequence_[channel_id - 1u]++, log_time, log_time, data);
  if (!chunk_has_messages_ || log_time < chunk_start_) chunk_start_ = log_time;
  if (!chunk_has_messages_ || log_time > chunk_end_) chunk_end_ = log_time;
  chunk_has_messages_ = true;
  if (stats_.message_count == 0 || log_time < stats_.start_time) stats_.start_time = log_time;
  if (stats_.message_count == 0 || log_time > stats_.end_time) stats_.end_time = log_time;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_records_.size() >= options_.chunk_bytes) end_chunk();
}

void Writer::end_chunk() {
  if (chunk_records_.empty()) return;
  record::ChunkIndex ix;
  ix.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ix.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ix.chunk_start_offset = pos_;
  ix.records_size = chunk_records_.size();
  // The records go out as they are, read once for their CRC; the data section's CRC is derived from it.
  const std::uint32_t records_crc = crc32(chunk_records_);
  scratch_.clear();
  record::chunk_prefix(scratch_, ix.start_time, ix.end_time, chunk_records_.size(), records_crc);
  ix.chunk_length = scratch_.size() + chunk_records_.size();
  emit(scratch_);
  data_crc_ = crc32_combine(data_crc_, records_crc, chunk_records_.size());
  pos_ += chunk_records_.size();
  file_.write(chunk_records_);
  const std::uint64_t indexes_start = pos_;
  scratch_.clear();
  for (const auto& [channel, entries] : chunk_index_entries_) {
    ix.message_index_offsets[channel] = indexes_start + scratch_.size();
    record::message_index(scratch_, channel, entries);
  }
  ix.message_index_length = scratch_.size();
  emit(scratch_);
  chunk_indexes_.push_back(std::move(ix));
  ++stats_.chunk_count;
  chunk_records_.clear();
  chunk_index_entries_.clear();
  chunk_has_messages_ = false;
}

void Writer::flush() {
  if (closed_) return;
  end_chunk();
  file_.flush();
}

void Writer::close() {
  if (closed_) {
    file_.close();  // throws again what failed before
    return;
  }
  closed_ = true;
  end_chunk();
  scratch_.clear();
  record::data_end(scratch_, data_crc_);
  pos_ += scratch_.size();
  file_.write(scratch_);

  // The summary, grouped by opcode, and an offset record for each group.
  const std::uint64_t summary_start = pos_;
  std::string summary = summary_schemas_;
  const std::uint64_t channels_at = summary_start + summary.size();
  summary += summary_channels_;
  const std::uint64_t chunk_indexes_at = summary_start + summary.size();
  for (const record::ChunkIndex& ix : chunk_indexes_) record::chunk_index(summary, ix);
  const std::uint64_t statistics_at = summary_start + summary.size();
  record::statistics(summary, stats_);
  const std::uint64_t offsets_at = summary_start + summary.size();
  const std::uint64_t end_of_summary = offsets_at;
  if (!summary_schemas_.empty()) record::summary_offset(summary, record::kSchema, summary_start, channels_at - summary_start);
  if (!summary_channels_.empty())
    record::summary_offset(summary, record::kChannel, channels_at, chunk_indexes_at - channels_at);
  if (!chunk_indexes_.empty())
    record::summary_offset(summary, record::kChunkIndex, chunk_indexes_at, statistics_at - chunk_indexes_at);
  record::summary_offset(summary, record::kStatistics, statistics_at, end_of_summary - statistics_at);
  // The footer's CRC covers the summary and the footer up to its summary_offset_start field.
  const std::size_t footer_at = summary.size();
  record::footer(summary, summary_start, offsets_at, 0);
  const std::uint32_t summary_crc = crc32(std::string_view(summary).substr(0, summary.size() - 4));
  summary.resize(footer_at);
  record::footer(summary, summary_start, offsets_at, summary_crc);
  summary.append(kMagic);
  pos_ += summary.size();
  file_.write(summary);
  file_.close();
}

}  // namespace tandem::io::mcap
