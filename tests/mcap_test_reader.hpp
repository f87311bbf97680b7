#pragma once
// A small, strict MCAP reader for the tests, written separately from the writer: it walks every
// record of a whole file in memory, recomputes every CRC, decompresses the chunks, follows every
// message index, chunk index and summary offset, and throws std::runtime_error naming the first
// thing that does not hold. It understands only what qpath writes (no attachments, metadata).

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

namespace qpath::test {

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
  std::size_t chunk = 0;  // index of the chunk it came from
};

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChunkInfo {
  std::uint64_t offset = 0, length = 0;  // the whole record
  std::uint64_t start = 0, end = 0, uncompressed_size = 0, compressed_size = 0;
  std::uint32_t crc = 0;
  std::string compression;
  std::size_t message_count = 0;
};

struct McapStats {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t start = 0, end = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapFile {
  std::string profile, library;
  std::map<std::uint16_t, McapSchema> schemas;    // from the data section
  std::map<std::uint16_t, McapChannel> channels;  // from the data section
  std::vector<McapMessage> messages;              // in file order
  std::vector<McapChunkInfo> chunks;
  McapStats stats;
  std::uint64_t summary_start = 0, summary_offset_start = 0, data_end_offset = 0;
  std::vector<std::uint8_t> summary_opcodes;  // record opcodes of the summary section in order
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> summary_offsets;  // start, len
};

inline void expect(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error(what);
}

inline std::uint32_t test_crc32(std::string_view s) {
  return static_cast<std::uint32_t>(
      ::crc32_z(0, reinterpret_cast<const Bytef*>(s.data()), s.size()));
}

// Reads little-endian fields from a byte range; every read is bounds-checked.
class McapCursor {
 public:
  McapCursor(std::string_view bytes, std::string what) : s_(bytes), what_(std::move(what)) {}
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return s_.size() - pos_; }
  bool done() const { return pos_ == s_.size(); }
  std::string_view take(std::size_t n) {
    expect(n <= left(), fmt::format("{}: needs {} bytes at {}, has {}", what_, n, pos_, left()));
    const std::string_view out = s_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  std::uint64_t le(std::size_t n) {
    const std::string_view b = take(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i)
      v |= std::uint64_t(static_cast<unsigned char>(b[i])) << 8 * i;
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() { return std::string(take(u32())); }

 private:
  std::string_view s_;
  std::string what_;
  std::size_t pos_ = 0;
};

struct McapRecord {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;  // of the opcode byte within the range read
  std::string_view content;
};

inline McapRecord next_record(McapCursor& c, std::uint64_t base = 0) {
  McapRecord r;
  r.offset = base + c.pos();
  r.opcode = c.u8();
  r.content = c.take(c.u64());
  return r;
}

inline std::string decompress(std::string_view data, const std::string& compression,
                              std::uint64_t size) {
  std::string out(size, '\0');
  if (compression.empty()) {
    expect(data.size() == size, "uncompressed chunk: records size != uncompressed_size");
    std::memcpy(out.data(), data.data(), size);
  } else if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
    expect(!ZSTD_isError(n) && n == size, "zstd chunk does not decompress to uncompressed_size");
  } else if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    expect(!LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)), "lz4 context");
    std::size_t out_size = out.size(), in_size = data.size();
    const std::size_t rc =
        LZ4F_decompress(ctx, out.data(), &out_size, data.data(), &in_size, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    expect(!LZ4F_isError(rc) && rc == 0 && out_size == size && in_size == data.size(),
           "lz4 chunk is not one complete LZ4 frame of uncompressed_size bytes");
  } else {
    throw std::runtime_error("unknown compression '" + compression + "'");
  }
  return out;
}

inline McapSchema parse_schema(std::string_view content) {
  McapCursor c(content, "Schema");
  McapSchema s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  s.data = c.str();
  expect(c.done(), "Schema has extra bytes");
  expect(s.id != 0, "Schema id 0");
  return s;
}

inline McapChannel parse_channel(std::string_view content) {
  McapCursor c(content, "Channel");
  McapChannel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  McapCursor m(c.take(c.u32()), "Channel metadata");
  while (!m.done()) {
    std::string k = m.str();
    ch.metadata[k] = m.str();
  }
  expect(c.done(), "Channel has extra bytes");
  return ch;
}

// Reads and checks a whole MCAP file held in memory.
inline McapFile read_mcap(const std::string& file) {
  static constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);
  McapFile f;
  expect(file.size() >= 8 + 9 + 8 + 29 + 8, "file too small");
  expect(std::string_view(file).substr(0, 8) == kMagic, "leading magic");
  expect(std::string_view(file).substr(file.size() - 8) == kMagic, "trailing magic");

  // Footer: the 29 bytes before the trailing magic.
  McapCursor fc(std::string_view(file).substr(file.size() - 8 - 29, 29), "Footer");
  expect(fc.u8() == 0x02 && fc.u64() == 20, "Footer opcode/length");
  f.summary_start = fc.u64();
  f.summary_offset_start = fc.u64();
  const std::uint32_t summary_crc = fc.u32();
  const std::size_t footer_offset = file.size() - 8 - 29;
  expect(f.summary_start > 0 && f.summary_start <= footer_offset, "summary_start");
  expect(summary_crc == test_crc32(std::string_view(file).substr(
                            f.summary_start, footer_offset + 25 - f.summary_start)),
         "summary CRC");

  // Data section.
  McapCursor c(std::string_view(file).substr(0, f.summary_start), "data section");
  c.take(8);
  const McapRecord header = next_record(c);
  expect(header.opcode == 0x01, "first record is not a Header");
  {
    McapCursor h(header.content, "Header");
    f.profile = h.str();
    f.library = h.str();
  }
  std::map<std::uint64_t, std::size_t> chunk_by_offset;
  bool data_end = false;
  while (!c.done()) {
    const McapRecord r = next_record(c);
    expect(!data_end, "records after DataEnd in the data section");
    if (r.opcode == 0x03) {
      const McapSchema s = parse_schema(r.content);
      expect(!f.schemas.count(s.id), "schema id repeated in the data section");
      f.schemas[s.id] = s;
    } else if (r.opcode == 0x04) {
      const McapChannel ch = parse_channel(r.content);
      expect(!f.channels.count(ch.id), "channel id repeated in the data section");
      expect(ch.schema_id == 0 || f.schemas.count(ch.schema_id), "channel before its schema");
      f.channels[ch.id] = ch;
    } else if (r.opcode == 0x06) {
      McapCursor k(r.content, "Chunk");
      McapChunkInfo info;
      info.offset = r.offset;
      info.length = 9 + r.content.size();
      info.start = k.u64();
      info.end = k.u64();
      info.uncompressed_size = k.u64();
      info.crc = k.u32();
      info.compression = k.str();
      const std::string_view compressed = k.take(k.u64());
      expect(k.done(), "Chunk has extra bytes");
      info.compressed_size = compressed.size();
      const std::string records = decompress(compressed, info.compression, info.uncompressed_size);
      expect(info.crc == test_crc32(records), "chunk CRC");
      // The chunk's records: messages only (qpath writes schemas and channels outside).
      std::map<std::uint64_t, std::size_t> message_at;  // offset in chunk -> message index
      std::uint64_t tmin = UINT64_MAX, tmax = 0;
      McapCursor rc(records, "chunk records");
      while (!rc.done()) {
        const McapRecord m = next_record(rc);
        expect(m.opcode == 0x05, "non-Message record in a chunk");
        McapCursor mc(m.content, "Message");
        McapMessage msg;
        msg.channel_id = mc.u16();
        msg.sequence = mc.u32();
        msg.log_time = mc.u64();
        msg.publish_time = mc.u64();
        msg.data = std::string(mc.take(mc.left()));
        msg.chunk = f.chunks.size();
        expect(f.channels.count(msg.channel_id), "message before its channel");
        tmin = std::min(tmin, msg.log_time);
        tmax = std::max(tmax, msg.log_time);
        message_at[m.offset] = f.messages.size();
        f.messages.push_back(std::move(msg));
        ++info.message_count;
      }
      expect(info.message_count > 0, "empty chunk");
      expect(info.start == tmin && info.end == tmax, "chunk time range != its messages'");
      // The message indexes right after the chunk: one per channel, covering every message once.
      std::map<std::uint16_t, std::size_t> per_channel;
      for (const auto& [off, i] : message_at) ++per_channel[f.messages[i].channel_id];
      std::size_t indexed = 0;
      for (std::size_t n = 0; n < per_channel.size(); ++n) {
        const McapRecord mi = next_record(c);
        expect(mi.opcode == 0x07, "expected a MessageIndex after the chunk");
        McapCursor ic(mi.content, "MessageIndex");
        const std::uint16_t channel = ic.u16();
        McapCursor entries(ic.take(ic.u32()), "MessageIndex entries");
        expect(ic.done(), "MessageIndex has extra bytes");
        expect(per_channel.count(channel), "MessageIndex for a channel without messages");
        std::uint64_t last_time = 0;
        std::size_t count = 0;
        while (!entries.done()) {
          const std::uint64_t t = entries.u64(), off = entries.u64();
          expect(off < records.size() && records[off] == 0x05,
                 "message index offset does not point at a Message opcode");
          expect(message_at.count(off) == 1, "offset not at a record start");
          const McapMessage& msg = f.messages[message_at.at(off)];
          expect(msg.channel_id == channel && msg.log_time == t, "index entry != message");
          expect(t >= last_time, "message index not sorted by log time");
          last_time = t;
          ++count;
        }
        expect(count == per_channel[channel], "message index count != messages in chunk");
        indexed += count;
      }
      expect(indexed == info.message_count, "not every message indexed");
      chunk_by_offset[info.offset] = f.chunks.size();
      f.chunks.push_back(info);
    } else if (r.opcode == 0x07) {
      throw std::runtime_error("MessageIndex not directly after a chunk");
    } else if (r.opcode == 0x0F) {
      McapCursor d(r.content, "DataEnd");
      const std::uint32_t crc = d.u32();
      expect(crc == test_crc32(std::string_view(file).substr(0, r.offset)), "data section CRC");
      f.data_end_offset = r.offset;
      data_end = true;
    } else {
      throw std::runtime_error(fmt::format("unexpected opcode {:#x} in data section", r.opcode));
    }
  }
  expect(data_end, "no DataEnd");

  // Summary section.
  const std::uint64_t summary_end = f.summary_offset_start ? f.summary_offset_start : footer_offset;
  McapCursor s(std::string_view(file).substr(f.summary_start, summary_end - f.summary_start),
               "summary");
  std::map<std::uint16_t, McapSchema> summary_schemas;
  std::map<std::uint16_t, McapChannel> summary_channels;
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;
  bool have_stats = false;
  std::size_t chunk_indexes = 0;
  while (!s.done()) {
    const McapRecord r = next_record(s, f.summary_start);
    if (f.summary_opcodes.empty() || f.summary_opcodes.back() != r.opcode) {
      expect(!groups.count(r.opcode), "summary records not grouped by opcode");
      groups[r.opcode] = {r.offset, 0};
    }
    groups[r.opcode].second = r.offset + 9 + r.content.size() - groups[r.opcode].first;
    f.summary_opcodes.push_back(r.opcode);
    if (r.opcode == 0x03) {
      const McapSchema sc = parse_schema(r.content);
      summary_schemas[sc.id] = sc;
    } else if (r.opcode == 0x04) {
      const McapChannel ch = parse_channel(r.content);
      summary_channels[ch.id] = ch;
    } else if (r.opcode == 0x0B) {
      expect(!have_stats, "two Statistics records");
      have_stats = true;
      McapCursor st(r.content, "Statistics");
      f.stats.message_count = st.u64();
      f.stats.schema_count = st.u16();
      f.stats.channel_count = st.u32();
      f.stats.attachment_count = st.u32();
      f.stats.metadata_count = st.u32();
      f.stats.chunk_count = st.u32();
      f.stats.start = st.u64();
      f.stats.end = st.u64();
      McapCursor m(st.take(st.u32()), "channel_message_counts");
      while (!m.done()) {
        const std::uint16_t id = m.u16();
        f.stats.channel_message_counts[id] = m.u64();
      }
      expect(st.done(), "Statistics has extra bytes");
    } else if (r.opcode == 0x08) {
      McapCursor ci(r.content, "ChunkIndex");
      const std::uint64_t start = ci.u64(), end = ci.u64(), offset = ci.u64(), length = ci.u64();
      expect(chunk_by_offset.count(offset), "chunk index offset is not a chunk");
      const McapChunkInfo& chunk = f.chunks[chunk_by_offset[offset]];
      expect(chunk_by_offset[offset] == chunk_indexes, "chunk indexes out of order");
      ++chunk_indexes;
      expect(start == chunk.start && end == chunk.end && length == chunk.length,
             "chunk index time range or length");
      McapCursor m(ci.take(ci.u32()), "message_index_offsets");
      std::uint64_t total = 0, first = UINT64_MAX;
      while (!m.done()) {
        const std::uint16_t channel = m.u16();
        const std::uint64_t at = m.u64();
        McapCursor mi(std::string_view(file).substr(at), "message index record");
        const McapRecord rec = next_record(mi, at);
        expect(rec.opcode == 0x07, "message_index_offsets does not point at a MessageIndex");
        expect(McapCursor(rec.content, "mi").u16() == channel, "message index of another channel");
        total += 9 + rec.content.size();
        first = std::min(first, at);
      }
      const std::uint64_t mi_length = ci.u64();
      expect(mi_length == total, "message_index_length");
      expect(first == chunk.offset + chunk.length, "message indexes not right after the chunk");
      expect(ci.str() == chunk.compression, "chunk index compression");
      expect(ci.u64() == chunk.compressed_size, "chunk index compressed_size");
      expect(ci.u64() == chunk.uncompressed_size, "chunk index uncompressed_size");
      expect(ci.done(), "ChunkIndex has extra bytes");
    } else {
      throw std::runtime_error(fmt::format("unexpected opcode {:#x} in summary", r.opcode));
    }
  }
  expect(have_stats, "no Statistics record");
  expect(chunk_indexes == f.chunks.size(), "not one chunk index per chunk");
  for (const auto& [id, sc] : f.schemas) {
    expect(summary_schemas.count(id) && summary_schemas[id].name == sc.name &&
               summary_schemas[id].data == sc.data,
           "summary schemas != data section schemas");
  }
  expect(summary_schemas.size() == f.schemas.size(), "summary schema count");
  for (const auto& [id, ch] : f.channels) {
    expect(summary_channels.count(id) && summary_channels[id].topic == ch.topic,
           "summary channels != data section channels");
  }
  expect(summary_channels.size() == f.channels.size(), "summary channel count");

  // Summary offsets: one per group, exactly.
  if (f.summary_offset_start) {
    McapCursor o(std::string_view(file).substr(f.summary_offset_start,
                                               footer_offset - f.summary_offset_start),
                 "summary offsets");
    while (!o.done()) {
      const McapRecord r = next_record(o);
      expect(r.opcode == 0x0E, "non-SummaryOffset record in the summary offset section");
      McapCursor so(r.content, "SummaryOffset");
      const std::uint8_t op = so.u8();
      const std::uint64_t start = so.u64(), length = so.u64();
      f.summary_offsets[op] = {start, length};
    }
  }
  expect(f.summary_offsets == groups, "summary offsets != summary groups");

  // Statistics against what was read.
  expect(f.stats.message_count == f.messages.size(), "statistics message_count");
  expect(f.stats.chunk_count == f.chunks.size(), "statistics chunk_count");
  expect(f.stats.schema_count == f.schemas.size(), "statistics schema_count");
  expect(f.stats.channel_count == f.channels.size(), "statistics channel_count");
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const auto& [id, ch] : f.channels) counts[id] = 0;
  std::uint64_t tmin = 0, tmax = 0;
  for (std::size_t i = 0; i < f.messages.size(); ++i) {
    ++counts[f.messages[i].channel_id];
    tmin = i == 0 ? f.messages[i].log_time : std::min(tmin, f.messages[i].log_time);
    tmax = std::max(tmax, f.messages[i].log_time);
  }
  expect(f.stats.channel_message_counts == counts, "statistics channel_message_counts");
  expect(f.stats.start == tmin && f.stats.end == tmax, "statistics time range");
  return f;
}

}  // namespace qpath::test
