// McapWriter: the data section (header, schemas, channels, chunks with their message indexes,
// attachments, Data End), then the summary and the footer at Close().
#include <fcntl.h>
#include <libdeflate.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <tuple>

#include "sonarvision/log/mcap.h"
#include "sonarvision/log/mcap_records.h"

namespace sv {

using mcap::Le;
using mcap::Record;
using mcap::Str;
using mcap::U8;

static_assert(std::endian::native == std::endian::little, "the writer copies native bytes");

// libdeflate's CRC-32 folds with carry-less multiplication where the processor has it: a
// tenth of the instructions of zlib's (the writer checksums every byte twice, uncompressed in
// the chunk and as written).
std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc) {
  return ::libdeflate_crc32(crc, bytes.data(), bytes.size());
}

McapWriter::McapWriter(std::filesystem::path path, McapWriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  if (options_.chunk_size < 1024) throw McapError("mcap: chunk size below 1 KiB");
  tmp_ = path_;
  if (!options_.in_place) tmp_ += ".tmp." + std::to_string(::getpid());
  chunk_records_.reserve(options_.chunk_size + (64 << 10));
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw McapError(path_.string() + ": cannot write the log");
  sync_fd_ = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
  std::string h;
  Str(h, options_.profile);
  Str(h, options_.library);
  Emit(std::string(mcap::kMagic));
  Emit(Record(mcap::kHeader, h));
}

void McapWriter::ZstdFree::operator()(ZSTD_CCtx_s* c) const { ZSTD_freeCCtx(c); }

McapWriter::~McapWriter() {
  if (sync_fd_ >= 0) ::close(sync_fd_);
  sync_fd_ = -1;
  if (!closed_ && options_.in_place) {
    try {
      FlushChunk();  // an unfinished log keeps what it was given (no summary: `log recover`)
    } catch (const std::exception&) {
    }
    out_.close();
  } else if (!closed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void McapWriter::Emit(const std::string& record) {
  out_.write(record.data(), static_cast<std::streamsize>(record.size()));
  if (!out_) throw McapError(path_.string() + ": write failed");
  data_crc_ = Crc32(record, data_crc_);
  offset_ += record.size();
  stats_.bytes = offset_;
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  if (schema_records_.size() >= 65534) throw McapError("mcap: too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 = no schema
  std::string c;
  Le<std::uint16_t>(c, id);
  Str(c, name);
  Str(c, encoding);
  Str(c, data);
  schema_records_.push_back(Record(mcap::kSchema, c));
  Emit(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::AddChannel(const std::string& topic, std::uint16_t schema_id,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (schema_id > schema_records_.size()) throw McapError("mcap: channel with an unknown schema");
  if (channel_records_.size() >= 65535) throw McapError("mcap: too many channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  std::string c, m;
  Le<std::uint16_t>(c, id);
  Le<std::uint16_t>(c, schema_id);
  Str(c, topic);
  Str(c, message_encoding);
  for (const auto& [k, v] : metadata) {
    Str(m, k);
    Str(m, v);
  }
  Str(c, m);
  channel_records_.push_back(Record(mcap::kChannel, c));
  Emit(channel_records_.back());
  channel_counts_.push_back(0);
  sequence_.push_back(0);
  chunk_index_.emplace_back();
  return id;
}

void McapWriter::Write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data) {
  Write(channel, log_time_ns, log_time_ns, data);
}

void McapWriter::Write(std::uint16_t channel, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::string_view data) {
  if (closed_) throw McapError(path_.string() + ": write after close");
  if (channel >= channel_records_.size()) throw McapError("mcap: message on an unknown channel");
  // Straight into the open chunk: opcode, length, then the fields, as one copy of a
  // little-endian header (no intermediate buffers).
  std::vector<IndexEntry>& index = chunk_index_[channel];
  if (index.empty()) chunk_channels_.push_back(channel);
  index.push_back({log_time_ns, chunk_records_.size()});
  char head[kMessageHead];
  head[0] = static_cast<char>(mcap::kMessage);
  const std::uint64_t length = 22 + data.size();
  const std::uint32_t sequence = sequence_[channel]++;
  std::memcpy(head + 1, &length, 8);
  std::memcpy(head + 9, &channel, 2);
  std::memcpy(head + 11, &sequence, 4);
  std::memcpy(head + 15, &log_time_ns, 8);
  std::memcpy(head + 23, &publish_time_ns, 8);
  chunk_records_.append(head, kMessageHead);
  chunk_records_.append(data);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  first_ns_ = std::min(first_ns_, log_time_ns);
  last_ns_ = std::max(last_ns_, log_time_ns);
  ++channel_counts_[channel];
  ++stats_.messages;
  if (chunk_records_.size() >= options_.chunk_size) FlushChunk();
}

const std::string& McapWriter::CompressChunk(std::string* compression) {
  if (options_.compression != McapCompression::kZstd) return chunk_records_;
  if (!zstd_) zstd_.reset(ZSTD_createCCtx());
  if (!zstd_) throw McapError("mcap: zstd: cannot create a compression context");
  body_.resize(ZSTD_compressBound(chunk_records_.size()));
  const std::size_t n =
      ZSTD_compressCCtx(zstd_.get(), body_.data(), body_.size(), chunk_records_.data(),
                        chunk_records_.size(), options_.zstd_level);
  if (ZSTD_isError(n)) throw McapError(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
  body_.resize(n);
  *compression = "zstd";
  return body_;
}

void McapWriter::EmitMessageIndexes(ChunkIndexEntry* e) {
  const std::uint64_t index_start = offset_;
  // In channel order; each entry's (log time, offset) pair is the record's layout already.
  std::sort(chunk_channels_.begin(), chunk_channels_.end());
  std::string m;
  for (const std::uint16_t ch : chunk_channels_) {
    std::vector<IndexEntry>& entries = chunk_index_[ch];
    const std::uint64_t bytes = entries.size() * sizeof(IndexEntry);
    m.clear();
    U8(m, mcap::kMessageIndex);
    Le<std::uint64_t>(m, 2 + 4 + bytes);
    Le<std::uint16_t>(m, ch);
    Le<std::uint32_t>(m, static_cast<std::uint32_t>(bytes));
    m.append(reinterpret_cast<const char*>(entries.data()), bytes);
    e->index_offsets[ch] = offset_;
    Emit(m);
    entries.clear();  // keeps its capacity for the next chunk
  }
  chunk_channels_.clear();
  e->index_length = offset_ - index_start;
}

void McapWriter::FlushChunk() {
  if (chunk_records_.empty()) return;
  const std::uint32_t crc = Crc32(chunk_records_);
  std::string compression;
  const std::string& body = CompressChunk(&compression);
  std::string c;
  c.reserve(body.size() + 48);
  Le<std::uint64_t>(c, chunk_start_ns_);
  Le<std::uint64_t>(c, chunk_end_ns_);
  Le<std::uint64_t>(c, chunk_records_.size());
  Le<std::uint32_t>(c, crc);
  Str(c, compression);
  Le<std::uint64_t>(c, body.size());
  c += body;
  ChunkIndexEntry e;
  e.start_ns = chunk_start_ns_;
  e.end_ns = chunk_end_ns_;
  e.offset = offset_;
  const std::string rec = Record(mcap::kChunk, c);
  e.length = rec.size();
  e.compressed = body.size();
  e.uncompressed = chunk_records_.size();
  e.compression = compression;
  Emit(rec);
  EmitMessageIndexes(&e);
  chunk_indexes_.push_back(e);
  ++stats_.chunks;
  if (options_.in_place) {
    // To the system at once: a SIGKILL from here on keeps this chunk readable.
    out_.flush();
    if (!out_) throw McapError(path_.string() + ": write failed");
  }
  if (options_.sync_bytes > 0 && sync_fd_ >= 0 && offset_ - synced_offset_ >= options_.sync_bytes) {
    // On the writer's thread while the run goes on: Close() then waits for the tail only.
    out_.flush();
    if (!out_) throw McapError(path_.string() + ": write failed");
    ::fdatasync(sync_fd_);
    synced_offset_ = offset_;
  }
  chunk_records_.clear();  // keeps its capacity for the next chunk
  chunk_start_ns_ = UINT64_MAX;
  chunk_end_ns_ = 0;
}

void McapWriter::FinishChunk() {
  if (closed_) return;
  FlushChunk();
}

void McapWriter::Attach(const std::string& name, const std::string& media_type,
                        std::string_view data, std::uint64_t log_time_ns) {
  FlushChunk();  // attachments live outside chunks
  std::string c;
  Le<std::uint64_t>(c, log_time_ns);
  Le<std::uint64_t>(c, log_time_ns);  // create time
  Str(c, name);
  Str(c, media_type);
  Le<std::uint64_t>(c, data.size());
  c.append(data);
  Le<std::uint32_t>(c, Crc32(c));
  AttachmentIndexEntry e{offset_, 0, log_time_ns, data.size(), name, media_type};
  const std::string rec = Record(mcap::kAttachment, c);
  e.length = rec.size();
  Emit(rec);
  attachment_indexes_.push_back(e);
  ++stats_.attachments;
}

std::string McapWriter::StatisticsRecord() const {
  std::string s, counts;
  Le<std::uint64_t>(s, stats_.messages);
  Le<std::uint16_t>(s, static_cast<std::uint16_t>(schema_records_.size()));
  Le<std::uint32_t>(s, static_cast<std::uint32_t>(channel_records_.size()));
  Le<std::uint32_t>(s, static_cast<std::uint32_t>(attachment_indexes_.size()));
  Le<std::uint32_t>(s, 0);  // metadata
  Le<std::uint32_t>(s, static_cast<std::uint32_t>(chunk_indexes_.size()));
  Le<std::uint64_t>(s, stats_.messages ? first_ns_ : 0);
  Le<std::uint64_t>(s, stats_.messages ? last_ns_ : 0);
  for (std::size_t ch = 0; ch < channel_counts_.size(); ++ch) {
    Le<std::uint16_t>(counts, static_cast<std::uint16_t>(ch));
    Le<std::uint64_t>(counts, channel_counts_[ch]);
  }
  Str(s, counts);
  return Record(mcap::kStatistics, s);
}

std::vector<std::string> McapWriter::ChunkIndexRecords() const {
  std::vector<std::string> ci;
  for (const ChunkIndexEntry& e : chunk_indexes_) {
    std::string c, offs;
    Le<std::uint64_t>(c, e.start_ns);
    Le<std::uint64_t>(c, e.end_ns);
    Le<std::uint64_t>(c, e.offset);
    Le<std::uint64_t>(c, e.length);
    for (const auto& [ch, off] : e.index_offsets) {
      Le<std::uint16_t>(offs, ch);
      Le<std::uint64_t>(offs, off);
    }
    Str(c, offs);
    Le<std::uint64_t>(c, e.index_length);
    Str(c, e.compression);
    Le<std::uint64_t>(c, e.compressed);
    Le<std::uint64_t>(c, e.uncompressed);
    ci.push_back(Record(mcap::kChunkIndex, c));
  }
  return ci;
}

std::vector<std::string> McapWriter::AttachmentIndexRecords() const {
  std::vector<std::string> ai;
  for (const AttachmentIndexEntry& e : attachment_indexes_) {
    std::string c;
    Le<std::uint64_t>(c, e.offset);
    Le<std::uint64_t>(c, e.length);
    Le<std::uint64_t>(c, e.log_time_ns);
    Le<std::uint64_t>(c, e.log_time_ns);
    Le<std::uint64_t>(c, e.size);
    Str(c, e.name);
    Str(c, e.media_type);
    ai.push_back(Record(mcap::kAttachmentIndex, c));
  }
  return ai;
}

void McapWriter::EmitSummaryAndFooter() {
  // The summary: groups of records, each pointed to by a summary offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const std::string& r : records) {
      Emit(r);
      summary_crc = Crc32(r, summary_crc);
    }
    groups.emplace_back(op, start, offset_ - start);
  };
  group(mcap::kSchema, schema_records_);
  group(mcap::kChannel, channel_records_);
  group(mcap::kStatistics, {StatisticsRecord()});
  group(mcap::kChunkIndex, ChunkIndexRecords());
  group(mcap::kAttachmentIndex, AttachmentIndexRecords());
  const std::uint64_t offsets_start = offset_;
  for (const auto& [op, start, length] : groups) {
    std::string c;
    U8(c, op);
    Le<std::uint64_t>(c, start);
    Le<std::uint64_t>(c, length);
    const std::string r = Record(mcap::kSummaryOffset, c);
    Emit(r);
    summary_crc = Crc32(r, summary_crc);
  }
  // The footer; its CRC covers the summary and the footer up to the CRC field.
  std::string f;
  U8(f, mcap::kFooter);
  Le<std::uint64_t>(f, 20);
  Le<std::uint64_t>(f, summary_start);
  Le<std::uint64_t>(f, offsets_start);
  summary_crc = Crc32(f, summary_crc);
  Le<std::uint32_t>(f, summary_crc);
  Emit(f);
}

void McapWriter::Close() {
  if (closed_) return;
  FlushChunk();
  std::string de;
  Le<std::uint32_t>(de, data_crc_);
  Emit(Record(mcap::kDataEnd, de));
  EmitSummaryAndFooter();
  Emit(std::string(mcap::kMagic));
  out_.flush();
  out_.close();
  if (!out_) throw McapError(path_.string() + ": write failed");
  // Durable before it replaces the target.
  if (sync_fd_ >= 0) {
    ::fsync(sync_fd_);
    ::close(sync_fd_);
    sync_fd_ = -1;
  }
  if (!options_.in_place) {
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw McapError(path_.string() + ": cannot rename the finished log: " + ec.message());
  }
  closed_ = true;
}

}  // namespace sv
