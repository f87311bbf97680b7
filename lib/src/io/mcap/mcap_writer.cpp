#include "qpath/io/mcap/mcap_writer.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include "qpath/source_location.hpp"

namespace qpath {

namespace {

// Opcodes (MCAP specification, "Records").
constexpr std::uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04,
                       kMessage = 0x05, kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08,
                       kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F;

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

// Little-endian serialization into a byte string.
void put_u8(std::string& s, std::uint8_t v) {
  s.push_back(static_cast<char>(v));
}
template <typename T>
void put_le(std::string& s, T v) {
  char bytes[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    bytes[i] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF);
  }
  s.append(bytes, sizeof(T));
}
void put_u16(std::string& s, std::uint16_t v) {
  put_le(s, v);
}
void put_u32(std::string& s, std::uint32_t v) {
  put_le(s, v);
}
void put_u64(std::string& s, std::uint64_t v) {
  put_le(s, v);
}

std::uint32_t checked_u32(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(fmt::format("MCAP: {} is too long ({} bytes; at most 4 GiB - 1)", what, n));
  }
  return static_cast<std::uint32_t>(n);
}
// String: u32 byte length + bytes; also used for the u32-length-prefixed Bytes of a Schema.
void put_string(std::string& s, std::string_view v, const char* what = "string") {
  put_u32(s, checked_u32(v.size(), what));
  s.append(v);
}

std::uint32_t crc32_of(std::uint32_t crc, std::string_view bytes) {
  return static_cast<std::uint32_t>(
      ::crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

// The Chunk record's compression field.
std::string_view chunk_compression_field(McapCompression c) {
  switch (c) {
    case McapCompression::none:
      return "";
    case McapCompression::zstd:
      return "zstd";
    case McapCompression::lz4:
      return "lz4";
  }
  return "";
}

}  // namespace

std::string_view mcap_compression_name(McapCompression compression) {
  switch (compression) {
    case McapCompression::none:
      return "none";
    case McapCompression::zstd:
      return "zstd";
    case McapCompression::lz4:
      return "lz4";
  }
  return "none";
}

std::optional<McapCompression> parse_mcap_compression(std::string_view name) {
  for (McapCompression c : {McapCompression::none, McapCompression::zstd, McapCompression::lz4}) {
    if (name == mcap_compression_name(c)) return c;
  }
  return std::nullopt;
}

std::string_view message_encoding_name(MessageEncoding encoding) {
  return encoding == MessageEncoding::json ? "json" : "cdr";
}

struct McapWriter::Compressors {
  ZSTD_CCtx* zstd = nullptr;
  ~Compressors() {
    if (zstd) ZSTD_freeCCtx(zstd);
  }
};

McapWriter::McapWriter(OutputFile& out, McapOptions options)
    : out_(out),
      options_(std::move(options)),
      compressors_(std::make_unique<Compressors>()),
      filling_(std::make_unique<Chunk>()),
      closed_(std::make_unique<Chunk>()) {
  if (options_.chunk_size_bytes < 1) {
    throw InputError("MCAP: chunk size must be at least 1 byte");
  }
  if (options_.compression == McapCompression::zstd &&
      (options_.zstd_level < ZSTD_minCLevel() || options_.zstd_level > ZSTD_maxCLevel())) {
    throw InputError(fmt::format("MCAP: zstd level {} is outside [{}, {}]", options_.zstd_level,
                                 ZSTD_minCLevel(), ZSTD_maxCLevel()));
  }
  // Reserve a little more than a chunk in both buffers (they take turns) so that the usual message
  // never reallocates.
  const std::size_t room = std::min<std::size_t>(options_.chunk_size_bytes, 64u << 20) + 4096;
  filling_->records.reserve(room);
  closed_->records.reserve(room);
  put(kMagic);
  std::string header;
  put_string(header, options_.profile, "profile");
  put_string(header, options_.library, "library");
  put_record(kHeader, header);
}

McapWriter::~McapWriter() {
  if (compressing_.valid()) compressing_.wait();
}

void McapWriter::put(std::string_view bytes) {
  out_.write(bytes);
  data_crc_ = crc32_of(data_crc_, bytes);
  offset_ += bytes.size();
}

void McapWriter::put_record(std::uint8_t opcode, std::string_view content) {
  std::string prefix;
  put_u8(prefix, opcode);
  put_u64(prefix, content.size());
  put(prefix);
  put(content);
}

void McapWriter::check_open(const char* what) const {
  if (finished_) throw InputError(fmt::format("MCAP: {} after finish()", what));
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  check_open("add_schema");
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw InputError("MCAP: too many schemas (at most 65535)");
  }
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string record;
  put_u16(record, id);
  put_string(record, name, "schema name");
  put_string(record, encoding, "schema encoding");
  put_string(record, data, "schema data");
  put_record(kSchema, record);
  schema_records_.push_back(std::move(record));
  stats_.schema_count = id;
  return id;
}

std::uint16_t McapWriter::add_channel(
    std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
    const std::vector<std::pair<std::string, std::string>>& metadata) {
  check_open("add_channel");
  if (schema_id > schema_records_.size()) {
    throw InputError(
        fmt::format("MCAP: channel '{}' refers to unknown schema id {}", topic, schema_id));
  }
  if (channel_records_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw InputError("MCAP: too many channels (at most 65535)");
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string record;
  put_u16(record, id);
  put_u16(record, schema_id);
  put_string(record, topic, "topic");
  put_string(record, message_encoding, "message encoding");
  std::string map;
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (metadata[i].first == metadata[j].first) {
        throw InputError(fmt::format("MCAP: channel '{}' has metadata key '{}' twice", topic,
                                     metadata[i].first));
      }
    }
    put_string(map, metadata[i].first, "metadata key");
    put_string(map, metadata[i].second, "metadata value");
  }
  put_string(record, map, "channel metadata");
  put_record(kChannel, record);
  channel_records_.push_back(std::move(record));
  sequence_.push_back(0);
  filling_->entries.emplace_back();
  stats_.channel_count = id;
  stats_.channel_message_counts.push_back(0);
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                               std::string_view data) {
  check_open("write_message");
  if (channel_id == 0 || channel_id > channel_records_.size()) {
    throw InputError(fmt::format("MCAP: message on unknown channel id {}", channel_id));
  }
  const std::size_t c = channel_id - 1u;
  Chunk& chunk = *filling_;
  std::vector<IndexEntry>& entries = chunk.entries[c];
  if (entries.empty()) chunk.channels.push_back(channel_id);
  if (chunk.records.empty()) {
    chunk.start_ns = chunk.end_ns = log_time_ns;
  } else {
    chunk.start_ns = std::min(chunk.start_ns, log_time_ns);
    chunk.end_ns = std::max(chunk.end_ns, log_time_ns);
  }
  entries.push_back({log_time_ns, chunk.records.size()});

  // Message: channel_id u16, sequence u32, log_time, publish_time, data (rest of the record).
  std::string& r = chunk.records;
  put_u8(r, kMessage);
  put_u64(r, 2 + 4 + 8 + 8 + data.size());
  put_u16(r, channel_id);
  put_u32(r, sequence_[c]++);
  put_u64(r, log_time_ns);
  put_u64(r, log_time_ns);
  r.append(data);

  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = stats_.message_end_time_ns = log_time_ns;
  } else {
    stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, log_time_ns);
    stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  }
  ++stats_.message_count;
  stats_.message_data_bytes += data.size();
  ++stats_.channel_message_counts[c];

  if (chunk.records.size() >= options_.chunk_size_bytes) close_chunk();
}

void McapWriter::compress(Chunk& chunk, const McapOptions& options, Compressors& compressors) {
  chunk.crc = crc32_of(0, chunk.records);
  chunk.compressed.clear();
  const std::string& in = chunk.records;
  switch (options.compression) {
    case McapCompression::none:
      break;
    case McapCompression::zstd: {
      if (!compressors.zstd) compressors.zstd = ZSTD_createCCtx();
      if (!compressors.zstd) throw InputError("MCAP: cannot create a zstd context");
      chunk.compressed.resize(ZSTD_compressBound(in.size()));
      const std::size_t n =
          ZSTD_compressCCtx(compressors.zstd, chunk.compressed.data(), chunk.compressed.size(),
                            in.data(), in.size(), options.zstd_level);
      if (ZSTD_isError(n)) {
        throw InputError(fmt::format("MCAP: zstd compression failed: {}", ZSTD_getErrorName(n)));
      }
      chunk.compressed.resize(n);
      break;
    }
    case McapCompression::lz4: {
      LZ4F_preferences_t preferences;
      std::fill_n(reinterpret_cast<unsigned char*>(&preferences), sizeof(preferences), 0);
      preferences.frameInfo.contentSize = in.size();
      preferences.frameInfo.blockMode = LZ4F_blockIndependent;
      chunk.compressed.resize(LZ4F_compressFrameBound(in.size(), &preferences));
      const std::size_t n = LZ4F_compressFrame(chunk.compressed.data(), chunk.compressed.size(),
                                               in.data(), in.size(), &preferences);
      if (LZ4F_isError(n)) {
        throw InputError(fmt::format("MCAP: lz4 compression failed: {}", LZ4F_getErrorName(n)));
      }
      chunk.compressed.resize(n);
      break;
    }
  }
}

void McapWriter::close_chunk() {
  if (filling_->records.empty()) return;  // the chunk holds messages only: no messages, no chunk
  write_closed_chunk();                   // the previous one, so that chunks keep their order
  std::swap(filling_, closed_);
  has_closed_ = true;
  // The new filling chunk reuses the written one's buffers (already cleared).
  filling_->entries.resize(channel_records_.size());
  if (options_.background_compression) {
    compressing_ = std::async(std::launch::async, [chunk = closed_.get(), this] {
      compress(*chunk, options_, *compressors_);
    });
  } else {
    compress(*closed_, options_, *compressors_);
  }
}

void McapWriter::write_closed_chunk() {
  if (!has_closed_) return;
  has_closed_ = false;
  if (compressing_.valid()) compressing_.get();  // rethrows a compression error
  Chunk& chunk = *closed_;
  if (stats_.chunk_count == std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("MCAP: too many chunks; use a larger chunk size");
  }
  const std::string_view records =
      options_.compression == McapCompression::none ? chunk.records : chunk.compressed;

  // Chunk: start, end, uncompressed_size, uncompressed_crc, compression, records (u64 + bytes).
  const std::string_view compression = chunk_compression_field(options_.compression);
  ChunkIndex index{};
  index.start_ns = chunk.start_ns;
  index.end_ns = chunk.end_ns;
  index.chunk_offset = offset_;
  index.compressed_size = records.size();
  index.uncompressed_size = chunk.records.size();
  scratch_.clear();
  put_u8(scratch_, kChunk);
  put_u64(scratch_, 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records.size());
  put_u64(scratch_, chunk.start_ns);
  put_u64(scratch_, chunk.end_ns);
  put_u64(scratch_, chunk.records.size());
  put_u32(scratch_, chunk.crc);
  put_string(scratch_, compression);
  put_u64(scratch_, records.size());
  put(scratch_);
  put(records);
  index.chunk_length = offset_ - index.chunk_offset;

  // One MessageIndex per channel with messages in the chunk, in channel id order, each sorted by
  // log time (stable, so equal times keep the order of writing).
  std::sort(chunk.channels.begin(), chunk.channels.end());
  const std::uint64_t indexes_start = offset_;
  for (const std::uint16_t channel_id : chunk.channels) {
    std::vector<IndexEntry>& entries = chunk.entries[channel_id - 1u];
    const auto by_time = [](const IndexEntry& a, const IndexEntry& b) {
      return a.log_time_ns < b.log_time_ns;
    };
    if (!std::is_sorted(entries.begin(), entries.end(), by_time)) {
      std::stable_sort(entries.begin(), entries.end(), by_time);
    }
    index.message_index_offsets.emplace_back(channel_id, offset_);
    scratch_.clear();
    put_u16(scratch_, channel_id);
    put_u32(scratch_, checked_u32(entries.size() * 16, "message index"));
    for (const IndexEntry& e : entries) {
      put_u64(scratch_, e.log_time_ns);
      put_u64(scratch_, e.offset);
    }
    put_record(kMessageIndex, scratch_);
    entries.clear();
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;

  chunk.records.clear();
  chunk.channels.clear();
}

void McapWriter::finish() {
  check_open("finish");
  close_chunk();
  write_closed_chunk();

  // DataEnd: CRC of every byte before it.
  {
    std::string content;
    put_u32(content, data_crc_);
    put_record(kDataEnd, content);
  }

  // Summary: Schema, Channel, Statistics and ChunkIndex groups, then one SummaryOffset per group.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto add_record = [&summary](std::uint8_t opcode, std::string_view content) {
    put_u8(summary, opcode);
    put_u64(summary, content.size());
    summary.append(content);
  };
  const auto begin_group = [&](std::uint8_t opcode) {
    groups.push_back({opcode, summary_start + summary.size(), 0});
  };
  const auto end_group = [&] {
    groups.back().length = summary_start + summary.size() - groups.back().start;
  };

  if (!schema_records_.empty()) {
    begin_group(kSchema);
    for (const std::string& r : schema_records_) add_record(kSchema, r);
    end_group();
  }
  if (!channel_records_.empty()) {
    begin_group(kChannel);
    for (const std::string& r : channel_records_) add_record(kChannel, r);
    end_group();
  }
  {
    std::string s;
    put_u64(s, stats_.message_count);
    put_u16(s, stats_.schema_count);
    put_u32(s, stats_.channel_count);
    put_u32(s, 0);  // attachment_count
    put_u32(s, 0);  // metadata_count
    put_u32(s, stats_.chunk_count);
    put_u64(s, stats_.message_start_time_ns);
    put_u64(s, stats_.message_end_time_ns);
    std::string counts;
    for (std::size_t c = 0; c < stats_.channel_message_counts.size(); ++c) {
      put_u16(counts, static_cast<std::uint16_t>(c + 1));
      put_u64(counts, stats_.channel_message_counts[c]);
    }
    put_string(s, counts, "channel message counts");
    begin_group(kStatistics);
    add_record(kStatistics, s);
    end_group();
  }
  if (!chunk_indexes_.empty()) {
    begin_group(kChunkIndex);
    std::string s;
    for (const ChunkIndex& ci : chunk_indexes_) {
      s.clear();
      put_u64(s, ci.start_ns);
      put_u64(s, ci.end_ns);
      put_u64(s, ci.chunk_offset);
      put_u64(s, ci.chunk_length);
      std::string offsets;
      for (const auto& [channel_id, offset] : ci.message_index_offsets) {
        put_u16(offsets, channel_id);
        put_u64(offsets, offset);
      }
      put_string(s, offsets, "message index offsets");
      put_u64(s, ci.message_index_length);
      put_string(s, chunk_compression_field(options_.compression));
      put_u64(s, ci.compressed_size);
      put_u64(s, ci.uncompressed_size);
      add_record(kChunkIndex, s);
    }
    end_group();
  }
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const Group& g : groups) {
    std::string s;
    put_u8(s, g.opcode);
    put_u64(s, g.start);
    put_u64(s, g.length);
    add_record(kSummaryOffset, s);
  }

  // Footer: summary_start, summary_offset_start, summary_crc (over the summary and the footer's
  // first 25 bytes).
  std::string footer;
  put_u8(footer, kFooter);
  put_u64(footer, 8 + 8 + 4);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  const std::uint32_t summary_crc = crc32_of(crc32_of(0, summary), footer);
  put_u32(footer, summary_crc);

  put(summary);
  put(footer);
  put(kMagic);
  finished_ = true;
  // Release the chunk buffers; the writer can do nothing more.
  filling_ = std::make_unique<Chunk>();
  closed_ = std::make_unique<Chunk>();
}

std::uint16_t add_json_channel(McapWriter& writer, std::string_view topic,
                               std::string_view schema_name, std::string_view schema_json) {
  return writer.add_channel(writer.add_schema(schema_name, "jsonschema", schema_json), topic,
                            "json");
}

}  // namespace qpath
