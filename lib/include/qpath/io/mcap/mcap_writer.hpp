#pragma once
// A streaming MCAP writer (https://mcap.dev/spec, written from the specification): header,
// schemas and channels in the data section, messages in chunks (none, zstd or lz4 frame
// compression) each followed by its message indexes, then data end, a summary section (schemas,
// channels, statistics, chunk indexes), summary offsets and the footer, with every CRC. Memory
// stays bounded by two chunks (plus one chunk index per written chunk) however many messages
// are written. The same calls give the same bytes.

#include <cstddef>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "qpath/io/output_file.hpp"

namespace qpath {

//! How the records inside each chunk are compressed.
enum class McapCompression {
  none,  //!< stored as they are (compression "")
  zstd,  //!< Zstandard (compression "zstd")
  lz4,   //!< LZ4 frame format (compression "lz4")
};

//! The command-line name of a compression: "none", "zstd" or "lz4".
std::string_view mcap_compression_name(McapCompression compression);

//! The compression named by "none", "zstd" or "lz4"; nullopt for any other name.
std::optional<McapCompression> parse_mcap_compression(std::string_view name);

//! How qpath's logs encode their messages (the writer itself takes any bytes).
enum class MessageEncoding {
  cdr,   //!< ROS 2 CDR with ros2msg schemas: compact, for Foxglove, PlotJuggler and ROS 2
  json,  //!< JSON with jsonschema schemas: readable text, the numbers as the CSV writes them
};

//! The command-line name of an encoding: "cdr" or "json".
std::string_view message_encoding_name(MessageEncoding encoding);

//! Settings of an MCAP file.
struct McapOptions {
  //! Compression of the chunks.
  McapCompression compression = McapCompression::zstd;
  //! A chunk is closed and written once its uncompressed records reach this size [bytes]; at
  //! least 1. A message larger than this gets a chunk of its own.
  //! 256 KiB: while the flight goes on, full chunks are compressed on the second thread, so
  //! that a one-lap CDR log costs no more wall time than its CSV (1 MiB left the one chunk of a
  //! lap to be compressed at the end: 1.15x); the files are as small (0.3 % smaller).
  std::size_t chunk_size_bytes = 256 * 1024;
  //! Compress and checksum each full chunk on a second thread while the next one fills; the
  //! bytes are the same either way. Memory then holds two chunks instead of one.
  bool background_compression = true;
  //! Zstandard compression level (negative: faster, 1 ... 19: smaller); used only with zstd.
  //! Level 1 is the default: on qpath's JSON it is faster than 3 and compresses as well.
  int zstd_level = 1;
  //! The Header's profile ("" = no well-known profile).
  std::string profile;
  //! How the path, requirements and sim logs encode their messages (not used by McapWriter).
  MessageEncoding message_encoding = MessageEncoding::cdr;
  //! The Header's library field: who wrote the file.
  std::string library = "qpath 0.1";
};

//! What has been written so far (the content of the Statistics record).
struct McapStatistics {
  std::uint64_t message_count = 0;          //!< messages written
  std::uint64_t message_data_bytes = 0;     //!< sum of the messages' data sizes [bytes]
  std::uint16_t schema_count = 0;           //!< schemas added
  std::uint32_t channel_count = 0;          //!< channels added
  std::uint32_t chunk_count = 0;            //!< chunks written to the output so far
  std::uint64_t message_start_time_ns = 0;  //!< earliest log time, 0 without messages [ns]
  std::uint64_t message_end_time_ns = 0;    //!< latest log time, 0 without messages [ns]
  std::vector<std::uint64_t> channel_message_counts;  //!< indexed by channel id - 1
};

//! Writes one MCAP file to an OutputFile. Construct (writes magic and Header), add schemas and
//! channels, write messages, then finish() (writes the summary and footer); commit the
//! OutputFile afterwards. A writer destroyed without finish() leaves an incomplete stream (the
//! OutputFile then removes its temporary file unless committed). Errors throw InputError.
class McapWriter {
 public:
  //! Starts the file: writes the magic and the Header. Throws InputError for invalid options.
  McapWriter(OutputFile& out, McapOptions options = {});
  //! Waits for a background compression and frees the buffers; does not finish the file.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  //! Adds a schema (written at once to the data section); returns its id (1, 2, ...).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  //! Adds a channel on a schema added before (0 = no schema); returns its id (1, 2, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::vector<std::pair<std::string, std::string>>& metadata = {});
  //! Appends a message to the current chunk; sequence is the channel's message count so far and
  //! publish time equals log time. Log times need not increase.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);
  //! Writes the last chunk, DataEnd, the summary, the summary offsets, the footer and the magic.
  //! Call once; nothing may be added afterwards.
  void finish();

  //! Counts so far (chunk_count counts chunks already written).
  const McapStatistics& statistics() const { return stats_; }
  //! Bytes written to the output so far.
  std::uint64_t bytes_written() const { return offset_; }

 private:
  struct IndexEntry {
    std::uint64_t log_time_ns;
    std::uint64_t offset;  // into the uncompressed chunk records
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, chunk_offset, chunk_length, message_index_length;
    std::uint64_t compressed_size, uncompressed_size;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
  };

  // A chunk's records with what goes after it: time range, per-channel index entries and, once
  // closed, its CRC and compressed records.
  struct Chunk {
    std::string records;  // uncompressed Message records
    std::uint64_t start_ns = 0, end_ns = 0;
    std::vector<std::vector<IndexEntry>> entries;  // by channel id - 1
    std::vector<std::uint16_t> channels;           // channels with messages in the chunk
    std::uint32_t crc = 0;
    std::string compressed;  // the records field when compressed
  };
  struct Compressors;  // zstd context, created on first use

  void put(std::string_view bytes);
  void put_record(std::uint8_t opcode, std::string_view content);
  void check_open(const char* what) const;
  void close_chunk();         // hands the filling chunk over for compression
  void write_closed_chunk();  // waits for the closed chunk's compression and writes it
  static void compress(Chunk& chunk, const McapOptions& options, Compressors& compressors);

  OutputFile& out_;
  McapOptions options_;
  std::uint64_t offset_ = 0;    // bytes written to out_
  std::uint32_t data_crc_ = 0;  // running CRC-32 of everything written (data section)
  bool finished_ = false;
  McapStatistics stats_;
  std::vector<std::string> schema_records_;   // content of each Schema record, by id - 1
  std::vector<std::string> channel_records_;  // content of each Channel record, by id - 1
  std::vector<std::uint32_t> sequence_;       // next sequence number per channel

  std::unique_ptr<Compressors> compressors_;
  std::unique_ptr<Chunk> filling_;  // receives messages
  std::unique_ptr<Chunk> closed_;   // full, being compressed, not yet written (if has_closed_)
  bool has_closed_ = false;
  std::future<void> compressing_;  // the background compression of closed_
  std::string scratch_;            // reused record buffer
  std::vector<ChunkIndex> chunk_indexes_;
};

//! Adds a "jsonschema" schema and a "json" channel on it for topic; returns the channel id.
std::uint16_t add_json_channel(McapWriter& writer, std::string_view topic,
                               std::string_view schema_name, std::string_view schema_json);

}  // namespace qpath
