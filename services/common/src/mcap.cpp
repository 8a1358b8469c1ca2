#include "echelon/common/mcap.hpp"

#include <zstd.h>

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>

#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"

namespace echelon::mcap {

namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
constexpr std::uint64_t kMaxChunkBytes = 256ULL << 20;

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

// Little-endian fields into a record's content (the specification's serialization).
struct Out {
  std::string s;
  void u8(std::uint8_t v) { s.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(std::string_view v) {
    u32(static_cast<std::uint32_t>(v.size()));
    s.append(v);
  }
  void map(const Metadata& m) {
    Out body;
    for (const auto& [k, v] : m) {
      body.str(k);
      body.str(v);
    }
    str(body.s);
  }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
};

std::string record(Op op, const std::string& content) {
  Out r;
  r.u8(op);
  r.u64(content.size());
  r.s += content;
  return r.s;
}

struct In {
  std::string_view s;
  std::size_t at = 0;
  bool has(std::size_t n) const { return s.size() - at >= n; }
  std::uint64_t le(int n) {
    if (!has(static_cast<std::size_t>(n))) throw InputError("truncated field");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= std::uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
    at += static_cast<std::size_t>(n);
    return v;
  }
  std::string_view bytes(std::size_t n) {
    if (!has(n)) throw InputError("truncated field");
    const auto b = s.substr(at, n);
    at += n;
    return b;
  }
  std::string_view str() { return bytes(le(4)); }
};

struct ChunkInfo {
  std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
  std::string compression;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
};

struct MetadataInfo {
  std::uint64_t offset, length;
  std::string name;
};

// Everything the summary section says about the data section before it.
struct Summary {
  std::vector<std::string> schemas, channels;  // whole records
  std::vector<ChunkInfo> chunks;
  std::vector<MetadataInfo> metadata;
  std::uint64_t messages = 0, start_ns = 0, end_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
};

void write_all(std::FILE* f, std::string_view bytes, const std::string& path) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
    throw InputError(path + ": cannot write the MCAP file");
}

// Data end, summary, summary offsets, footer and magic, from `offset` (where the data section
// ends, with `data_crc` its CRC so far).
void finish(std::FILE* f, const std::string& path, std::uint64_t offset, std::uint32_t data_crc,
            const Summary& sm) {
  Out de;
  de.u32(data_crc);
  const std::string data_end = record(kDataEnd, de.s);
  std::string tail = data_end;
  const std::uint64_t summary_start = offset + data_end.size();
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset + tail.size();
    for (const auto& r : records) tail += r;
    groups.push_back({op, start, offset + tail.size() - start});
  };
  group(kSchema, sm.schemas);
  group(kChannel, sm.channels);
  Out st;
  st.u64(sm.messages);
  st.u16(static_cast<std::uint16_t>(sm.schemas.size()));
  st.u32(static_cast<std::uint32_t>(sm.channels.size()));
  st.u32(0);  // attachments
  st.u32(static_cast<std::uint32_t>(sm.metadata.size()));
  st.u32(static_cast<std::uint32_t>(sm.chunks.size()));
  st.u64(sm.start_ns);
  st.u64(sm.end_ns);
  Out counts;
  for (const auto& [id, n] : sm.channel_counts) {
    counts.u16(id);
    counts.u64(n);
  }
  st.str(counts.s);
  group(kStatistics, {record(kStatistics, st.s)});
  std::vector<std::string> chunk_indexes;
  for (const auto& c : sm.chunks) {
    Out ci;
    ci.u64(c.start_ns);
    ci.u64(c.end_ns);
    ci.u64(c.offset);
    ci.u64(c.length);
    Out offsets;
    for (const auto& [id, at] : c.index_offsets) {
      offsets.u16(id);
      offsets.u64(at);
    }
    ci.str(offsets.s);
    ci.u64(c.index_length);
    ci.str(c.compression);
    ci.u64(c.compressed);
    ci.u64(c.uncompressed);
    chunk_indexes.push_back(record(kChunkIndex, ci.s));
  }
  group(kChunkIndex, chunk_indexes);
  std::vector<std::string> metadata_indexes;
  for (const auto& m : sm.metadata) {
    Out mi;
    mi.u64(m.offset);
    mi.u64(m.length);
    mi.str(m.name);
    metadata_indexes.push_back(record(kMetadataIndex, mi.s));
  }
  group(kMetadataIndex, metadata_indexes);
  const std::uint64_t summary_offset_start = offset + tail.size();
  for (const auto& g : groups) {
    Out so;
    so.u8(g.op);
    so.u64(g.start);
    so.u64(g.length);
    tail += record(kSummaryOffset, so.s);
  }
  // The footer's CRC covers the summary and summary offset sections and the footer up to it.
  Out footer;
  footer.u8(kFooter);
  footer.u64(8 + 8 + 4);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  std::uint32_t crc = crc32(std::string_view(tail).substr(data_end.size()));
  crc = crc32(footer.s, crc);
  footer.u32(crc);
  tail += footer.s;
  tail += kMagic;
  write_all(f, tail, path);
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const char ch : bytes)
    crc = kCrcTable[(crc ^ static_cast<unsigned char>(ch)) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(path + ": cannot create the MCAP file: " + std::strerror(errno));
  Out h;
  h.str(options_.profile);
  h.str(options_.library);
  const std::string start = std::string(kMagic) + record(kHeader, h.s);
  emit_raw(start);
  offset_ = start.size();
  data_crc_ = crc32(start);
}

Writer::~Writer() {
  if (!file_) return;
  try {
    close();
  } catch (const std::exception& e) {
    log::error("{}", e.what());
  }
}

void Writer::emit_raw(std::string_view bytes) {
  if (!file_) return;  // failed before: nothing more is written
  try {
    write_all(file_, bytes, path_);
  } catch (...) {
    fail();
    throw;
  }
}

void Writer::fail() {
  std::fclose(file_);
  file_ = nullptr;
  failed_ = true;
}

void Writer::emit(const std::string& rec) {
  emit_raw(rec);
  data_crc_ = crc32(rec, data_crc_);
  offset_ += rec.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Out s;
  s.u16(id);
  s.str(name);
  s.str(encoding);
  s.str(data);
  schema_records_.push_back(record(kSchema, s.s));
  emit(schema_records_.back());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding, const Metadata& metadata) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Out c;
  c.u16(id);
  c.u16(schema_id);
  c.str(topic);
  c.str(message_encoding);
  c.map(metadata);
  channel_records_.push_back(record(kChannel, c.s));
  emit(channel_records_.back());
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::string_view data) {
  if (channel_id == 0 || channel_id > channel_records_.size())
    throw std::invalid_argument("mcap: no channel " + std::to_string(channel_id));
  if (!file_) return;  // failed before (or closed): nothing more is written
  if (!chunk_.empty() &&
      (chunk_.size() >= options_.chunk_bytes ||
       log_time_ns - std::min(log_time_ns, chunk_start_ns_) >= options_.chunk_span_ns))
    emit_chunk();
  if (chunk_index_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Out m;
  m.u8(kMessage);
  m.u64(2 + 4 + 8 + 8 + data.size());
  m.u16(channel_id);
  m.u32(sequence);
  m.u64(log_time_ns);
  m.u64(publish_time_ns);
  chunk_ += m.s;
  chunk_.append(data);
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
}

void Writer::add_metadata(const std::string& name, const Metadata& metadata) {
  Out m;
  m.str(name);
  m.map(metadata);
  const std::string rec = record(kMetadata, m.s);
  metadata_indexes_.push_back({offset_, rec.size(), name});
  emit(rec);
}

void Writer::close_chunk() {
  if (!chunk_.empty()) emit_chunk();
}

void Writer::emit_chunk() {
  std::string_view payload = chunk_;
  std::string compression;
  if (options_.compression == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n =
        ZSTD_compress(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    payload = std::string_view(compressed_.data(), n);
    compression = "zstd";
  }
  Out c;
  c.u64(chunk_start_ns_);
  c.u64(chunk_end_ns_);
  c.u64(chunk_.size());
  c.u32(crc32(chunk_));
  c.str(compression);
  c.u64(payload.size());
  c.s.append(payload);
  const std::string chunk = record(kChunk, c.s);
  ChunkIndex ci{chunk_start_ns_, chunk_end_ns_, offset_, chunk.size(), 0,
                payload.size(),  chunk_.size(), {}};
  // The chunk and its indexes in one write: a kill leaves both or neither (recover checks).
  std::string group = chunk;
  for (const auto& [channel, entries] : chunk_index_) {
    Out mi;
    mi.u16(channel);
    Out list;
    for (const auto& [t, at] : entries) {
      list.u64(t);
      list.u64(at);
    }
    mi.str(list.s);
    ci.index_offsets[channel] = offset_ + group.size();
    group += record(kMessageIndex, mi.s);
  }
  ci.index_length = group.size() - chunk.size();
  emit(group);
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  // A killed recorder keeps every chunk written so far.
  if (file_ && std::fflush(file_) != 0) {
    fail();
    throw InputError(path_ + ": cannot write the MCAP file");
  }
}

void Writer::close() {
  if (!file_) return;
  close_chunk();
  if (!file_) return;  // the chunk's write failed (and said so)
  std::FILE* f = file_;
  Summary sm;
  sm.schemas = schema_records_;
  sm.channels = channel_records_;
  const std::string compression = options_.compression == Compression::kZstd ? "zstd" : "";
  for (const auto& c : chunk_indexes_)
    sm.chunks.push_back({c.start_ns, c.end_ns, c.offset, c.length, c.index_length, c.compressed,
                         c.uncompressed, compression, c.index_offsets});
  for (const auto& m : metadata_indexes_) sm.metadata.push_back({m.offset, m.length, m.name});
  sm.messages = message_count_;
  sm.start_ns = start_ns_;
  sm.end_ns = end_ns_;
  sm.channel_counts = channel_counts_;
  file_ = nullptr;
  try {
    finish(f, path_, offset_, data_crc_, sm);
  } catch (...) {
    std::fclose(f);
    failed_ = true;
    throw;
  }
  if (std::fclose(f) != 0) {
    failed_ = true;
    throw InputError(path_ + ": cannot write the MCAP file");
  }
}

Recovery recover(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  if (bytes.compare(0, kMagic.size(), kMagic) != 0) throw InputError(path + ": not an MCAP file");
  Recovery r;
  if (bytes.size() >= 2 * kMagic.size() &&
      bytes.compare(bytes.size() - kMagic.size(), kMagic.size(), kMagic) == 0) {
    r.was_complete = true;
    r.kept_bytes = bytes.size();
    return r;
  }
  Summary sm;
  std::uint64_t keep = kMagic.size();  // the end of the last record kept
  // A chunk is kept once every message in it is indexed (its message indexes follow it).
  struct Pending {
    ChunkInfo info;
    std::map<std::uint16_t, std::vector<std::uint64_t>> times;  // from the chunk's records
    std::map<std::uint16_t, std::uint64_t> indexed;
    std::uint64_t end = 0;
  };
  std::optional<Pending> pending;
  bool torn = false;
  const auto settle = [&] {
    if (!pending) return;
    std::map<std::uint16_t, std::uint64_t> counts;
    for (const auto& [ch, ts] : pending->times) counts[ch] = ts.size();
    if (counts != pending->indexed) {
      torn = true;  // its indexes were cut off: drop it and what follows
      pending.reset();
      return;
    }
    for (const auto& [ch, ts] : pending->times)
      for (const std::uint64_t t : ts) {
        if (sm.messages == 0) sm.start_ns = sm.end_ns = t;
        sm.start_ns = std::min(sm.start_ns, t);
        sm.end_ns = std::max(sm.end_ns, t);
        ++sm.messages;
        ++sm.channel_counts[ch];
      }
    sm.chunks.push_back(pending->info);
    ++r.chunks;
    keep = pending->end;
    pending.reset();
  };
  In file{bytes, kMagic.size()};
  // The first record is the Header (the writer writes it with the magic, in one write).
  if (bytes.size() < kMagic.size() + 9 ||
      static_cast<std::uint8_t>(bytes[kMagic.size()]) != kHeader)
    throw InputError(path + ": no Header record after the magic: not a recording this can mend");
  try {
    while (!torn && file.has(9)) {
      const std::uint64_t at = file.at;
      const auto op = static_cast<std::uint8_t>(file.le(1));
      // Opcode 0 is no record: a tail of zeros (blocks a crash left unwritten) ends the file.
      if (op == 0) break;
      const std::uint64_t len = file.le(8);
      if (!file.has(len)) break;  // the record the kill tore
      In body{file.bytes(len)};
      const std::string_view whole = std::string_view(bytes).substr(at, file.at - at);
      if (op == kMessageIndex && pending) {
        const auto channel = static_cast<std::uint16_t>(body.le(2));
        pending->indexed[channel] = body.le(4) / 16;
        pending->info.index_offsets[channel] = at;
        pending->info.index_length += whole.size();
        pending->end = file.at;
        continue;
      }
      settle();
      if (torn || op == kDataEnd) break;
      if (op == kSchema) sm.schemas.emplace_back(whole);
      if (op == kChannel) sm.channels.emplace_back(whole);
      if (op == kMetadata) sm.metadata.push_back({at, whole.size(), std::string(body.str())});
      if (op == kChunk) {
        Pending p;
        p.info.start_ns = body.le(8);
        p.info.end_ns = body.le(8);
        p.info.uncompressed = body.le(8);
        const auto crc = static_cast<std::uint32_t>(body.le(4));
        p.info.compression = std::string(body.str());
        p.info.compressed = body.le(8);
        const std::string_view payload = body.bytes(p.info.compressed);
        p.info.offset = at;
        p.info.length = whole.size();
        p.info.index_length = 0;
        p.end = file.at;
        // What a chunk claims before anything is allocated for it: echelon's are 1 MiB.
        if (p.info.uncompressed > kMaxChunkBytes)
          throw InputError("a chunk claims " + std::to_string(p.info.uncompressed) +
                           " bytes uncompressed (at most " + std::to_string(kMaxChunkBytes) +
                           " are read)");
        std::string plain;
        if (p.info.compression == "zstd") {
          plain.resize(p.info.uncompressed);
          const std::size_t n =
              ZSTD_decompress(plain.data(), plain.size(), payload.data(), payload.size());
          if (ZSTD_isError(n) || n != plain.size()) throw InputError("a chunk does not decompress");
        } else if (p.info.compression.empty()) {
          plain = std::string(payload);
        } else {
          throw InputError("chunk compression '" + p.info.compression + "' is not supported");
        }
        if (crc != 0 && crc32(plain) != crc) throw InputError("a chunk fails its CRC");
        In records{plain};
        while (records.has(9)) {
          const auto rop = static_cast<std::uint8_t>(records.le(1));
          In rec{records.bytes(records.le(8))};
          if (rop != kMessage) continue;
          const auto channel = static_cast<std::uint16_t>(rec.le(2));
          rec.le(4);
          p.times[channel].push_back(rec.le(8));
        }
        pending = std::move(p);
        continue;
      }
      keep = file.at;
    }
    settle();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  // Into a new file, then renamed over the old one: a failure on the way leaves the original.
  const std::string_view kept = std::string_view(bytes).substr(0, keep);
  const std::string tmp = path + ".recovering";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError(tmp + ": cannot write: " + std::strerror(errno));
  try {
    write_all(f, kept, tmp);
    finish(f, tmp, keep, crc32(kept), sm);
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rewrite");
  }
  r.messages = sm.messages;
  r.kept_bytes = keep;
  r.dropped_bytes = bytes.size() - keep;
  return r;
}

}  // namespace echelon::mcap
