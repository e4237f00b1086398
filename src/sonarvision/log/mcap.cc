#include "sonarvision/log/mcap.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace sv {
namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::uint64_t kMaxChunk = 256ull << 20;

void U8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <typename T>
void Le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void Str(std::string& b, std::string_view s) {
  Le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
std::string Record(std::uint8_t op, const std::string& content) {
  std::string r;
  r.reserve(content.size() + 9);
  U8(r, op);
  Le<std::uint64_t>(r, content.size());
  r += content;
  return r;
}

// Reads little-endian fields from a record's content, refusing to run past its end.
class Cursor {
 public:
  Cursor(std::string_view b, const std::string* where, std::uint64_t base)
      : b_(b), where_(where), base_(base) {}
  std::uint8_t U8(const char* f) { return static_cast<std::uint8_t>(Take(1, f)[0]); }
  template <typename T>
  T Le(const char* f) {
    const std::string_view s = Take(sizeof(T), f);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(s[i])) << (8 * i));
    return v;
  }
  std::string_view Str(const char* f) { return Take(Le<std::uint32_t>(f), f); }
  std::string_view Take(std::uint64_t n, const char* f) {
    if (n > b_.size() - pos_)
      throw McapError(*where_ + ": offset " + std::to_string(base_ + pos_) + ": " + f +
                      " runs past the end of its record");
    const std::string_view s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string_view Rest() {
    const std::string_view s = b_.substr(pos_);
    pos_ = b_.size();
    return s;
  }
  std::uint64_t pos() const { return pos_; }
  bool done() const { return pos_ >= b_.size(); }

 private:
  std::string_view b_;
  const std::string* where_;
  std::uint64_t base_;
  std::uint64_t pos_ = 0;
};

}  // namespace

std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc) {
  return static_cast<std::uint32_t>(
      ::crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

// ---------------------------------------------------------------------------------- writer

McapWriter::McapWriter(std::filesystem::path path, McapWriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  if (options_.chunk_size < 1024) throw McapError("mcap: chunk size below 1 KiB");
  tmp_ = path_;
  tmp_ += ".tmp." + std::to_string(::getpid());
  chunk_records_.reserve(options_.chunk_size + (64 << 10));
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw McapError(path_.string() + ": cannot write the log");
  sync_fd_ = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
  std::string h;
  Str(h, options_.profile);
  Str(h, options_.library);
  Emit(std::string(kMagic));
  Emit(Record(kHeader, h));
}

void McapWriter::ZstdFree::operator()(ZSTD_CCtx_s* c) const { ZSTD_freeCCtx(c); }

McapWriter::~McapWriter() {
  if (sync_fd_ >= 0) ::close(sync_fd_);
  if (!closed_) {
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
  schema_records_.push_back(Record(kSchema, c));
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
  channel_records_.push_back(Record(kChannel, c));
  Emit(channel_records_.back());
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::Write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data) {
  Write(channel, log_time_ns, log_time_ns, data);
}

void McapWriter::Write(std::uint16_t channel, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::string_view data) {
  if (closed_) throw McapError(path_.string() + ": write after close");
  if (channel >= channel_records_.size()) throw McapError("mcap: message on an unknown channel");
  // Straight into the open chunk: opcode, length, then the fields (no intermediate copies).
  chunk_index_[channel].emplace_back(log_time_ns, chunk_records_.size());
  U8(chunk_records_, kMessage);
  Le<std::uint64_t>(chunk_records_, 22 + data.size());
  Le<std::uint16_t>(chunk_records_, channel);
  Le<std::uint32_t>(chunk_records_, sequence_[channel]++);
  Le<std::uint64_t>(chunk_records_, log_time_ns);
  Le<std::uint64_t>(chunk_records_, publish_time_ns);
  chunk_records_.append(data);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  first_ns_ = std::min(first_ns_, log_time_ns);
  last_ns_ = std::max(last_ns_, log_time_ns);
  ++channel_counts_[channel];
  ++stats_.messages;
  if (chunk_records_.size() >= options_.chunk_size) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_records_.empty()) return;
  const std::uint32_t crc = Crc32(chunk_records_);
  std::string compression;
  const std::string* body = &chunk_records_;
  if (options_.compression == McapCompression::kZstd) {
    if (!zstd_) zstd_.reset(ZSTD_createCCtx());
    if (!zstd_) throw McapError("mcap: zstd: cannot create a compression context");
    body_.resize(ZSTD_compressBound(chunk_records_.size()));
    const std::size_t n =
        ZSTD_compressCCtx(zstd_.get(), body_.data(), body_.size(), chunk_records_.data(),
                          chunk_records_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw McapError(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    body_.resize(n);
    body = &body_;
    compression = "zstd";
  }
  std::string c;
  c.reserve(body->size() + 48);
  Le<std::uint64_t>(c, chunk_start_ns_);
  Le<std::uint64_t>(c, chunk_end_ns_);
  Le<std::uint64_t>(c, chunk_records_.size());
  Le<std::uint32_t>(c, crc);
  Str(c, compression);
  Le<std::uint64_t>(c, body->size());
  c += *body;
  ChunkIndexEntry e;
  e.start_ns = chunk_start_ns_;
  e.end_ns = chunk_end_ns_;
  e.offset = offset_;
  const std::string rec = Record(kChunk, c);
  e.length = rec.size();
  e.compressed = body->size();
  e.uncompressed = chunk_records_.size();
  e.compression = compression;
  Emit(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [ch, entries] : chunk_index_) {
    std::string m, arr;
    Le<std::uint16_t>(m, ch);
    for (const auto& [t, off] : entries) {
      Le<std::uint64_t>(arr, t);
      Le<std::uint64_t>(arr, off);
    }
    Str(m, arr);
    e.index_offsets[ch] = offset_;
    Emit(Record(kMessageIndex, m));
  }
  e.index_length = offset_ - index_start;
  chunk_indexes_.push_back(e);
  ++stats_.chunks;
  if (options_.sync_bytes > 0 && sync_fd_ >= 0 && offset_ - synced_offset_ >= options_.sync_bytes) {
    // On the writer's thread while the run goes on: Close() then waits for the tail only.
    out_.flush();
    if (!out_) throw McapError(path_.string() + ": write failed");
    ::fdatasync(sync_fd_);
    synced_offset_ = offset_;
  }
  chunk_records_.clear();  // keeps its capacity for the next chunk
  chunk_index_.clear();
  chunk_start_ns_ = UINT64_MAX;
  chunk_end_ns_ = 0;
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
  const std::string rec = Record(kAttachment, c);
  e.length = rec.size();
  Emit(rec);
  attachment_indexes_.push_back(e);
  ++stats_.attachments;
}

void McapWriter::Close() {
  if (closed_) return;
  FlushChunk();
  std::string de;
  Le<std::uint32_t>(de, data_crc_);
  Emit(Record(kDataEnd, de));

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
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  {
    std::string s, counts;
    Le<std::uint64_t>(s, stats_.messages);
    Le<std::uint16_t>(s, static_cast<std::uint16_t>(schema_records_.size()));
    Le<std::uint32_t>(s, static_cast<std::uint32_t>(channel_records_.size()));
    Le<std::uint32_t>(s, static_cast<std::uint32_t>(attachment_indexes_.size()));
    Le<std::uint32_t>(s, 0);  // metadata
    Le<std::uint32_t>(s, static_cast<std::uint32_t>(chunk_indexes_.size()));
    Le<std::uint64_t>(s, stats_.messages ? first_ns_ : 0);
    Le<std::uint64_t>(s, stats_.messages ? last_ns_ : 0);
    for (const auto& [ch, n] : channel_counts_) {
      Le<std::uint16_t>(counts, ch);
      Le<std::uint64_t>(counts, n);
    }
    Str(s, counts);
    group(kStatistics, {Record(kStatistics, s)});
  }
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
    ci.push_back(Record(kChunkIndex, c));
  }
  group(kChunkIndex, ci);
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
    ai.push_back(Record(kAttachmentIndex, c));
  }
  group(kAttachmentIndex, ai);
  const std::uint64_t offsets_start = offset_;
  for (const auto& [op, start, length] : groups) {
    std::string c;
    U8(c, op);
    Le<std::uint64_t>(c, start);
    Le<std::uint64_t>(c, length);
    const std::string r = Record(kSummaryOffset, c);
    Emit(r);
    summary_crc = Crc32(r, summary_crc);
  }
  // The footer; its CRC covers the summary and the footer up to the CRC field.
  std::string f;
  U8(f, kFooter);
  Le<std::uint64_t>(f, 20);
  Le<std::uint64_t>(f, summary_start);
  Le<std::uint64_t>(f, offsets_start);
  summary_crc = Crc32(f, summary_crc);
  Le<std::uint32_t>(f, summary_crc);
  Emit(f);
  Emit(std::string(kMagic));
  out_.flush();
  out_.close();
  if (!out_) throw McapError(path_.string() + ": write failed");
  // Durable before it replaces the target.
  if (sync_fd_ >= 0) {
    ::fsync(sync_fd_);
    ::close(sync_fd_);
    sync_fd_ = -1;
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw McapError(path_.string() + ": cannot rename the finished log: " + ec.message());
  closed_ = true;
}

// ---------------------------------------------------------------------------------- reader

McapReader::McapReader(const std::filesystem::path& path) : name_(path.string()) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw McapError(name_ + ": cannot read (" + ec.message() + ")");
  if (size > (4ull << 30)) throw McapError(name_ + ": larger than 4 GiB");
  std::ifstream in(path, std::ios::binary);
  bytes_.resize(size);
  if (!in.read(bytes_.data(), static_cast<std::streamsize>(size)))
    throw McapError(name_ + ": cannot read");
  Check();
}

McapReader::McapReader(std::string bytes, std::string name)
    : name_(std::move(name)), bytes_(std::move(bytes)) {
  Check();
}

void McapReader::Check() {
  const std::string_view b(bytes_);
  if (b.size() < 8 || b.substr(0, 8) != kMagic)
    throw McapError(name_ + ": not an MCAP file (no leading magic)");
  constexpr std::size_t kFooterRecord = 1 + 8 + 20;
  if (b.size() < 8 + kFooterRecord + 8 || b.substr(b.size() - 8) != kMagic)
    throw McapError(name_ + ": truncated (no trailing magic: the writer did not finish)");
  const std::size_t footer_at = b.size() - 8 - kFooterRecord;
  Cursor f(b.substr(footer_at, kFooterRecord), &name_, footer_at);
  if (f.U8("footer opcode") != kFooter || f.Le<std::uint64_t>("footer length") != 20)
    throw McapError(name_ + ": offset " + std::to_string(footer_at) + ": no footer record");
  const auto summary_start = f.Le<std::uint64_t>("summary_start");
  const auto offsets_start = f.Le<std::uint64_t>("summary_offset_start");
  const auto summary_crc = f.Le<std::uint32_t>("summary_crc");
  if (summary_start > footer_at || offsets_start > footer_at ||
      (offsets_start != 0 && offsets_start < summary_start))
    throw McapError(name_ + ": footer offsets outside the file");
  info_.summary = summary_start != 0;
  if (summary_start != 0 && summary_crc != 0) {
    const std::uint32_t got =
        Crc32(b.substr(summary_start, footer_at + 1 + 8 + 16 - summary_start));
    if (got != summary_crc) throw McapError(name_ + ": summary CRC mismatch");
  }
  Scan(nullptr, &info_, &channels_);
  // The summary's statistics must agree with what the data section holds.
  if (summary_start != 0) {
    std::uint64_t pos = summary_start;
    const std::uint64_t end = offsets_start != 0 ? offsets_start : footer_at;
    while (pos < end) {
      Cursor r(b.substr(pos, end - pos), &name_, pos);
      const std::uint8_t op = r.U8("opcode");
      const auto len = r.Le<std::uint64_t>("record length");
      const std::string_view content = r.Take(len, "record");
      if (op == kStatistics) {
        Cursor s(content, &name_, pos + 9);
        const auto count = s.Le<std::uint64_t>("message_count");
        if (count != info_.messages)
          throw McapError(name_ + ": the summary counts " + std::to_string(count) +
                          " messages, the data section holds " + std::to_string(info_.messages));
      }
      pos += 9 + len;
    }
  }
}

void McapReader::Scan(const std::function<void(const McapMessageView&)>* f, McapFileInfo* info,
                      std::map<std::uint16_t, McapChannelInfo>* channels) const {
  // Either the collecting pass (info and channels given, filled) or a reading pass (f given).
  const bool collect = info != nullptr;
  const std::map<std::uint16_t, McapChannelInfo>& known = collect ? *channels : channels_;
  std::map<std::uint16_t, std::pair<std::string, std::string>> schemas;  // id -> name, encoding
  const std::string_view b(bytes_);
  bool header = false, data_end = false;
  auto handle = [&](std::uint8_t op, std::string_view content, std::uint64_t at, bool in_chunk) {
    Cursor c(content, &name_, at + 9);
    switch (op) {
      case kHeader:
        if (in_chunk)
          throw McapError(name_ + ": offset " + std::to_string(at) + ": header in a chunk");
        if (collect) {
          info->profile = std::string(c.Str("profile"));
          info->library = std::string(c.Str("library"));
        }
        header = true;
        break;
      case kSchema: {
        const auto id = c.Le<std::uint16_t>("schema id");
        const std::string name(c.Str("schema name"));
        const std::string enc(c.Str("schema encoding"));
        c.Str("schema data");
        if (id == 0) throw McapError(name_ + ": offset " + std::to_string(at) + ": schema id 0");
        schemas[id] = {name, enc};
        break;
      }
      case kChannel: {
        McapChannelInfo ch;
        ch.id = c.Le<std::uint16_t>("channel id");
        const auto schema = c.Le<std::uint16_t>("schema id");
        ch.topic = std::string(c.Str("topic"));
        ch.message_encoding = std::string(c.Str("message encoding"));
        c.Str("metadata");
        if (schema != 0) {
          const auto it = schemas.find(schema);
          if (it == schemas.end())
            throw McapError(name_ + ": offset " + std::to_string(at) + ": channel " + ch.topic +
                            " names schema " + std::to_string(schema) + ", not defined before it");
          ch.schema_name = it->second.first;
          ch.schema_encoding = it->second.second;
        }
        if (collect && !(*channels).count(ch.id)) (*channels)[ch.id] = ch;
        break;
      }
      case kMessage: {
        McapMessageView m;
        const auto id = c.Le<std::uint16_t>("channel id");
        m.sequence = c.Le<std::uint32_t>("sequence");
        m.log_time_ns = c.Le<std::uint64_t>("log_time");
        m.publish_time_ns = c.Le<std::uint64_t>("publish_time");
        m.data = c.Rest();
        const auto it = known.find(id);
        if (it == known.end())
          throw McapError(name_ + ": offset " + std::to_string(at) + ": message on channel " +
                          std::to_string(id) + ", not defined before it");
        m.channel = &it->second;
        if (collect) {
          ++(*channels)[id].messages;
          if (info->messages == 0 || m.log_time_ns < info->start_ns) info->start_ns = m.log_time_ns;
          info->end_ns = std::max(info->end_ns, m.log_time_ns);
          ++info->messages;
        } else {
          (*f)(m);
        }
        break;
      }
      default:
        break;  // indexes, metadata: not needed to read the messages
    }
  };
  std::uint64_t pos = 8;
  while (pos < b.size() && !data_end) {
    Cursor r(b.substr(pos), &name_, pos);
    const std::uint8_t op = r.U8("opcode");
    const auto len = r.Le<std::uint64_t>("record length");
    const std::string_view content = r.Take(len, "record");
    if (!header && op != kHeader)
      throw McapError(name_ + ": offset " + std::to_string(pos) +
                      ": the first record is not a header");
    if (op == kChunk) {
      Cursor c(content, &name_, pos + 9);
      c.Le<std::uint64_t>("message_start_time");
      c.Le<std::uint64_t>("message_end_time");
      const auto usize = c.Le<std::uint64_t>("uncompressed_size");
      const auto ucrc = c.Le<std::uint32_t>("uncompressed_crc");
      const std::string compression(c.Str("compression"));
      const std::string_view data = c.Take(c.Le<std::uint64_t>("records length"), "records");
      if (usize > kMaxChunk)
        throw McapError(name_ + ": offset " + std::to_string(pos) + ": chunk over 1 GiB");
      std::string plain;
      if (compression.empty()) {
        plain.assign(data);
      } else if (compression == "zstd") {
        // The frame's own size (when it states one) must agree before anything is allocated.
        const unsigned long long fcs = ZSTD_getFrameContentSize(data.data(), data.size());
        if (fcs == ZSTD_CONTENTSIZE_ERROR)
          throw McapError(name_ + ": offset " + std::to_string(pos) +
                          ": chunk is not a zstd frame");
        if (fcs != ZSTD_CONTENTSIZE_UNKNOWN && fcs != usize)
          throw McapError(name_ + ": offset " + std::to_string(pos) + ": zstd frame of " +
                          std::to_string(fcs) + " bytes in a chunk of " + std::to_string(usize));
        plain.resize(usize);
        const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size());
        if (ZSTD_isError(n) || n != usize)
          throw McapError(name_ + ": offset " + std::to_string(pos) +
                          ": chunk does not decompress (" +
                          (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong size") + ")");
      } else {
        throw McapError(name_ + ": offset " + std::to_string(pos) + ": compression '" +
                        compression + "' not supported");
      }
      if (plain.size() != usize)
        throw McapError(name_ + ": offset " + std::to_string(pos) + ": chunk size mismatch");
      if (ucrc != 0 && Crc32(plain) != ucrc)
        throw McapError(name_ + ": offset " + std::to_string(pos) + ": chunk CRC mismatch");
      if (collect) {
        ++info->chunks;
        if (std::find(info->compressions.begin(), info->compressions.end(), compression) ==
            info->compressions.end())
          info->compressions.push_back(compression);
      }
      std::uint64_t p = 0;
      while (p < plain.size()) {
        Cursor ir(std::string_view(plain).substr(p), &name_, pos);
        const std::uint8_t iop = ir.U8("chunk record opcode");
        const auto ilen = ir.Le<std::uint64_t>("chunk record length");
        const std::string_view icontent = ir.Take(ilen, "chunk record");
        handle(iop, icontent, pos, true);
        p += 9 + ilen;
      }
    } else if (op == kDataEnd) {
      Cursor c(content, &name_, pos + 9);
      const auto crc = c.Le<std::uint32_t>("data_section_crc");
      if (crc != 0 && Crc32(b.substr(0, pos)) != crc)
        throw McapError(name_ + ": data section CRC mismatch");
      data_end = true;
    } else if (op == kAttachment) {
      Cursor c(content, &name_, pos + 9);
      c.Le<std::uint64_t>("log_time");
      c.Le<std::uint64_t>("create_time");
      const std::string name(c.Str("attachment name"));
      c.Str("media type");
      c.Take(c.Le<std::uint64_t>("data length"), "attachment data");
      const std::uint64_t covered = c.pos();
      const auto crc = c.Le<std::uint32_t>("attachment crc");
      if (crc != 0 && Crc32(content.substr(0, covered)) != crc)
        throw McapError(name_ + ": attachment " + name + ": CRC mismatch");
      if (collect) info->attachments.push_back(name);
    } else if (op == kFooter) {
      break;  // a file without Data End (allowed by the specification)
    } else {
      handle(op, content, pos, false);
    }
    pos += 9 + len;
  }
  if (collect) {
    for (const auto& [id, ch] : *channels) info->channels.push_back(ch);
  }
}

void McapReader::ForEachMessage(const std::function<void(const McapMessageView&)>& f) const {
  Scan(&f, nullptr, nullptr);
}

std::optional<std::string> McapReader::Attachment(const std::string& wanted) const {
  const std::string_view b(bytes_);
  std::uint64_t pos = 8;
  while (pos + 9 <= b.size()) {
    Cursor r(b.substr(pos), &name_, pos);
    const std::uint8_t op = r.U8("opcode");
    const auto len = r.Le<std::uint64_t>("record length");
    const std::string_view content = r.Take(len, "record");
    if (op == kDataEnd || op == kFooter) break;
    if (op == kAttachment) {
      Cursor c(content, &name_, pos + 9);
      c.Le<std::uint64_t>("log_time");
      c.Le<std::uint64_t>("create_time");
      const std::string name(c.Str("attachment name"));
      c.Str("media type");
      const std::string_view data = c.Take(c.Le<std::uint64_t>("data length"), "attachment data");
      if (name == wanted) return std::string(data);
    }
    pos += 9 + len;
  }
  return std::nullopt;
}

}  // namespace sv
