// A writer of MCAP files (https://mcap.dev/spec, major version 0), written from the
// specification: messages go into zstd-compressed chunks, each followed by its message
// indexes, and closing the file adds the summary (schemas, channels, statistics, chunk and
// metadata indexes, summary offsets) that indexed readers such as Foxglove start from.
//
// Made for a recorder that can be killed: every chunk is written whole and flushed to the
// kernel before the next begins, so a file cut off by SIGKILL holds every closed chunk and ends
// on a record boundary (a streaming reader reads it; `recover` turns it into an indexed file).
// The output depends only on what is written, in what order: a lockstep run's file repeats
// byte for byte.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace echelon::mcap {

// CRC-32 (ISO-HDLC, the polynomial of zlib and of the MCAP specification), continued from
// `crc` (0 to start).
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

enum class Compression { kNone, kZstd };

struct WriterOptions {
  Compression compression = Compression::kZstd;
  // A chunk is closed when its records reach this many bytes (uncompressed) or when its
  // messages span this much log time: a killed recorder loses at most that much. Both are
  // functions of what was written, so the file stays deterministic.
  std::size_t chunk_bytes = 1 << 20;
  std::uint64_t chunk_span_ns = 1'000'000'000;
  std::string profile;  // the header's profile ("" or an x- name)
  std::string library = "echelon";
};

using Metadata = std::map<std::string, std::string>;

class Writer {
 public:
  // Creates (truncates) `path`; throws InputError naming it when it cannot be written.
  Writer(const std::string& path, WriterOptions options = {});
  // Closes the file if close() was not called (errors are logged, not thrown).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids from 1, in the order of the calls.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding, const Metadata& metadata = {});
  // One message; `sequence` is the publisher's counter (or the recorder's).
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::string_view data);
  // A Metadata record (outside chunks), indexed in the summary.
  void add_metadata(const std::string& name, const Metadata& metadata);
  // Writes the open chunk now (for example before a long pause).
  void close_chunk();
  // The open chunk, the data end, the summary and the footer. Throws on a write error.
  // A write error (here or in any call before) is thrown once: the file is closed then and
  // every later call writes nothing (what was written stays, for recover()).
  void close();
  bool failed() const { return failed_; }

  std::uint64_t messages() const { return message_count_; }
  std::uint32_t chunks() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }

 private:
  struct Schema {
    std::uint16_t id;
    std::string record;  // the whole record, for the summary's copy
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void emit(const std::string& record);  // into the data section
  void emit_raw(std::string_view bytes);
  void fail();  // closes the file after a write error
  void emit_chunk();

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schema_records_, channel_records_;
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its records and, per channel, (log time, offset in the records).
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::string compressed_;
};

// What `recover` found in a file cut off before its summary.
struct Recovery {
  std::uint64_t chunks = 0, messages = 0;
  std::uint64_t kept_bytes = 0, dropped_bytes = 0;  // a torn last record is dropped
  bool was_complete = false;                        // the file had its footer already
};

// Makes a file cut off mid-write (a killed recorder) a complete, indexed MCAP file again: keeps
// every whole record up to the last whole chunk with its message indexes, then writes the data
// end, the summary and the footer. A complete file is left as it is. Throws InputError naming
// the file when it is not MCAP.
Recovery recover(const std::string& path);

}  // namespace echelon::mcap
