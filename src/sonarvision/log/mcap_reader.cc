// McapReader: the checks of a whole file (magic, footer, summary CRC, statistics) and the scan
// of its data section, record by record and inside chunks.
#include <zstd.h>

#include <algorithm>

#include "sonarvision/log/mcap.h"
#include "sonarvision/log/mcap_records.h"

namespace sv {
namespace {

using mcap::Cursor;

using Channels = std::map<std::uint16_t, McapChannelInfo>;
using MessageFn = std::function<void(const McapMessageView&)>;

/// One pass over the data section: either the collecting pass (info and channels given, filled)
/// or a reading pass (f given, called for every message).
class Scanner {
 public:
  Scanner(const std::string& name, std::string_view bytes, const MessageFn* f, McapFileInfo* info,
          Channels* channels, const Channels& known)
      : name_(name), b_(bytes), f_(f), info_(info), channels_(channels), known_(known) {}

  /// Prefix mode: a record that fails ends the scan instead of throwing; `readable_end` is then
  /// its offset and `problem` the reason (the info and channels as they were before it).
  void Run(std::uint64_t* readable_end = nullptr, std::string* problem = nullptr) {
    std::uint64_t pos = 8;
    while (pos < b_.size() && !data_end_) {
      if (!readable_end) {
        pos = Record(pos);
        continue;
      }
      const McapFileInfo info = info_ ? *info_ : McapFileInfo{};
      const Channels channels = channels_ ? *channels_ : Channels{};
      try {
        pos = Record(pos);
      } catch (const McapError& e) {
        if (info_) *info_ = info;
        if (channels_) *channels_ = channels;
        *problem = e.what();
        break;
      }
      *readable_end = pos;
    }
  }

 private:
  /// The record at `pos`; returns the offset after it.
  std::uint64_t Record(std::uint64_t pos) {
    {
      Cursor r(b_.substr(pos), &name_, pos);
      const std::uint8_t op = r.U8("opcode");
      const auto len = r.Le<std::uint64_t>("record length");
      const std::string_view content = r.Take(len, "record");
      if (!header_ && op != mcap::kHeader)
        throw McapError(name_ + ": offset " + std::to_string(pos) +
                        ": the first record is not a header");
      if (op == mcap::kChunk) {
        Chunk(content, pos);
      } else if (op == mcap::kDataEnd) {
        DataEnd(content, pos);
      } else if (op == mcap::kAttachment) {
        Attachment(content, pos);
      } else if (op == mcap::kFooter) {
        data_end_ = true;  // a file without Data End (allowed by the specification)
      } else {
        Handle(op, content, pos, false);
      }
      return pos + 9 + len;
    }
  }

  bool collect() const { return info_ != nullptr; }
  std::string At(std::uint64_t at) const { return name_ + ": offset " + std::to_string(at); }

  /// A record of the data section or of a chunk (at: the offset of the record, or of its chunk).
  void Handle(std::uint8_t op, std::string_view content, std::uint64_t at, bool in_chunk) {
    Cursor c(content, &name_, at + 9);
    switch (op) {
      case mcap::kHeader:
        Header(c, at, in_chunk);
        break;
      case mcap::kSchema:
        Schema(c, at);
        break;
      case mcap::kChannel:
        Channel(c, at);
        break;
      case mcap::kMessage:
        Message(c, at);
        break;
      default:
        break;  // indexes, metadata: not needed to read the messages
    }
  }

  void Header(Cursor& c, std::uint64_t at, bool in_chunk) {
    if (in_chunk) throw McapError(At(at) + ": header in a chunk");
    if (collect()) {
      info_->profile = std::string(c.Str("profile"));
      info_->library = std::string(c.Str("library"));
    }
    header_ = true;
  }

  void Schema(Cursor& c, std::uint64_t at) {
    const auto id = c.Le<std::uint16_t>("schema id");
    const std::string name(c.Str("schema name"));
    const std::string enc(c.Str("schema encoding"));
    const std::string data(c.Str("schema data"));
    if (id == 0) throw McapError(At(at) + ": schema id 0");
    schemas_[id] = {name, enc, data};
  }

  void Channel(Cursor& c, std::uint64_t at) {
    McapChannelInfo ch;
    ch.id = c.Le<std::uint16_t>("channel id");
    const auto schema = c.Le<std::uint16_t>("schema id");
    ch.topic = std::string(c.Str("topic"));
    ch.message_encoding = std::string(c.Str("message encoding"));
    Cursor meta(c.Str("metadata"), &name_, at);
    while (!meta.done()) {
      const std::string key(meta.Str("metadata key"));
      ch.metadata[key] = std::string(meta.Str("metadata value"));
    }
    ch.schema_id = schema;
    if (schema != 0) {
      const auto it = schemas_.find(schema);
      if (it == schemas_.end())
        throw McapError(At(at) + ": channel " + ch.topic + " names schema " +
                        std::to_string(schema) + ", not defined before it");
      ch.schema_name = it->second.name;
      ch.schema_encoding = it->second.encoding;
      ch.schema_data = it->second.data;
    }
    if (collect() && !(*channels_).count(ch.id)) (*channels_)[ch.id] = ch;
  }

  void Message(Cursor& c, std::uint64_t at) {
    McapMessageView m;
    const auto id = c.Le<std::uint16_t>("channel id");
    m.sequence = c.Le<std::uint32_t>("sequence");
    m.log_time_ns = c.Le<std::uint64_t>("log_time");
    m.publish_time_ns = c.Le<std::uint64_t>("publish_time");
    m.data = c.Rest();
    const auto it = known_.find(id);
    if (it == known_.end())
      throw McapError(At(at) + ": message on channel " + std::to_string(id) +
                      ", not defined before it");
    m.channel = &it->second;
    if (collect()) {
      ++(*channels_)[id].messages;
      if (info_->messages == 0 || m.log_time_ns < info_->start_ns) info_->start_ns = m.log_time_ns;
      info_->end_ns = std::max(info_->end_ns, m.log_time_ns);
      ++info_->messages;
    } else {
      (*f_)(m);
    }
  }

  /// The chunk's records decompressed (zstd) or copied (uncompressed), checked against the
  /// chunk's stated size.
  std::string Decompress(std::string_view data, const std::string& compression, std::uint64_t usize,
                         std::uint64_t pos) const {
    std::string plain;
    if (compression.empty()) {
      plain.assign(data);
    } else if (compression == "zstd") {
      // The frame's own size (when it states one) must agree before anything is allocated.
      const unsigned long long fcs = ZSTD_getFrameContentSize(data.data(), data.size());
      if (fcs == ZSTD_CONTENTSIZE_ERROR) throw McapError(At(pos) + ": chunk is not a zstd frame");
      if (fcs != ZSTD_CONTENTSIZE_UNKNOWN && fcs != usize)
        throw McapError(At(pos) + ": zstd frame of " + std::to_string(fcs) +
                        " bytes in a chunk of " + std::to_string(usize));
      plain.resize(usize);
      const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size());
      if (ZSTD_isError(n) || n != usize)
        throw McapError(At(pos) + ": chunk does not decompress (" +
                        (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong size") + ")");
    } else {
      throw McapError(At(pos) + ": compression '" + compression + "' not supported");
    }
    if (plain.size() != usize) throw McapError(At(pos) + ": chunk size mismatch");
    return plain;
  }

  void Chunk(std::string_view content, std::uint64_t pos) {
    Cursor c(content, &name_, pos + 9);
    c.Le<std::uint64_t>("message_start_time");
    c.Le<std::uint64_t>("message_end_time");
    const auto usize = c.Le<std::uint64_t>("uncompressed_size");
    const auto ucrc = c.Le<std::uint32_t>("uncompressed_crc");
    const std::string compression(c.Str("compression"));
    const std::string_view data = c.Take(c.Le<std::uint64_t>("records length"), "records");
    if (usize > mcap::kMaxChunk) throw McapError(At(pos) + ": chunk over 1 GiB");
    const std::string plain = Decompress(data, compression, usize, pos);
    if (ucrc != 0 && Crc32(plain) != ucrc) throw McapError(At(pos) + ": chunk CRC mismatch");
    if (collect()) {
      ++info_->chunks;
      if (std::find(info_->compressions.begin(), info_->compressions.end(), compression) ==
          info_->compressions.end())
        info_->compressions.push_back(compression);
    }
    std::uint64_t p = 0;
    while (p < plain.size()) {
      Cursor ir(std::string_view(plain).substr(p), &name_, pos);
      const std::uint8_t iop = ir.U8("chunk record opcode");
      const auto ilen = ir.Le<std::uint64_t>("chunk record length");
      const std::string_view icontent = ir.Take(ilen, "chunk record");
      Handle(iop, icontent, pos, true);
      p += 9 + ilen;
    }
  }

  void DataEnd(std::string_view content, std::uint64_t pos) {
    Cursor c(content, &name_, pos + 9);
    const auto crc = c.Le<std::uint32_t>("data_section_crc");
    if (crc != 0 && Crc32(b_.substr(0, pos)) != crc)
      throw McapError(At(pos) + ": data section CRC mismatch");
    data_end_ = true;
  }

  void Attachment(std::string_view content, std::uint64_t pos) {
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
    if (collect()) info_->attachments.push_back(name);
  }

  const std::string& name_;
  const std::string_view b_;
  const MessageFn* f_;
  McapFileInfo* info_;
  Channels* channels_;
  const Channels& known_;
  struct SchemaInfo {
    std::string name, encoding, data;
  };
  std::map<std::uint16_t, SchemaInfo> schemas_;
  bool header_ = false, data_end_ = false;
};

}  // namespace

McapReader::McapReader(const std::filesystem::path& path, McapReadMode mode)
    : mode_(mode), name_(path.string()) {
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

McapReader::McapReader(std::string bytes, std::string name, McapReadMode mode)
    : mode_(mode), name_(std::move(name)), bytes_(std::move(bytes)) {
  Check();
}

void McapReader::Check() {
  const std::uint64_t size = bytes_.size();
  if (mode_ == McapReadMode::kWhole) {
    CheckWhole();
  } else {
    try {
      CheckWhole();
    } catch (const McapError& whole) {
      if (bytes_.size() < 8 || std::string_view(bytes_).substr(0, 8) != mcap::kMagic) throw;
      // The readable prefix: records up to the first that is torn or fails a check.
      info_ = {};
      channels_.clear();
      std::uint64_t end = 8;
      std::string problem;
      Scanner(name_, bytes_, nullptr, &info_, &channels_, channels_).Run(&end, &problem);
      for (const auto& [id, ch] : channels_) info_.channels.push_back(ch);
      if (problem.empty()) {  // every record whole: only the end is missing
        std::string why = whole.what();
        if (why.rfind(name_ + ": ", 0) == 0) why = why.substr(name_.size() + 2);
        problem = name_ + ": offset " + std::to_string(end) + ": " + why;
      }
      info_.complete = false;
      info_.problem = problem;
      bytes_.resize(end);  // the reading passes stop where the readable part ends
    }
  }
  info_.file_bytes = size;
  info_.readable_bytes = bytes_.size();
}

void McapReader::CheckWhole() {
  const std::string_view b(bytes_);
  if (b.size() < 8 || b.substr(0, 8) != mcap::kMagic)
    throw McapError(name_ + ": not an MCAP file (no leading magic)");
  constexpr std::size_t kFooterRecord = 1 + 8 + 20;
  if (b.size() < 8 + kFooterRecord + 8 || b.substr(b.size() - 8) != mcap::kMagic)
    throw McapError(name_ + ": truncated (no trailing magic: the writer did not finish)");
  const std::size_t footer_at = b.size() - 8 - kFooterRecord;
  Cursor f(b.substr(footer_at, kFooterRecord), &name_, footer_at);
  if (f.U8("footer opcode") != mcap::kFooter || f.Le<std::uint64_t>("footer length") != 20)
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
      if (op == mcap::kStatistics) {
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
  Scanner(name_, bytes_, f, info, channels, collect ? *channels : channels_).Run();
  if (collect) {
    for (const auto& [id, ch] : *channels) info->channels.push_back(ch);
  }
}

void McapReader::ForEachMessage(const std::function<void(const McapMessageView&)>& f) const {
  Scan(&f, nullptr, nullptr);
}

std::optional<std::string> McapReader::Attachment(const std::string& wanted) const {
  for (McapAttachment& a : Attachments())
    if (a.name == wanted) return std::move(a.data);
  return std::nullopt;
}

std::vector<McapAttachment> McapReader::Attachments() const {
  std::vector<McapAttachment> out;
  const std::string_view b(bytes_);
  std::uint64_t pos = 8;
  while (pos + 9 <= b.size()) {
    Cursor r(b.substr(pos), &name_, pos);
    const std::uint8_t op = r.U8("opcode");
    const auto len = r.Le<std::uint64_t>("record length");
    const std::string_view content = r.Take(len, "record");
    if (op == mcap::kDataEnd || op == mcap::kFooter) break;
    if (op == mcap::kAttachment) {
      Cursor c(content, &name_, pos + 9);
      McapAttachment a;
      a.log_time_ns = c.Le<std::uint64_t>("log_time");
      c.Le<std::uint64_t>("create_time");
      a.name = std::string(c.Str("attachment name"));
      a.media_type = std::string(c.Str("media type"));
      a.data = std::string(c.Take(c.Le<std::uint64_t>("data length"), "attachment data"));
      out.push_back(std::move(a));
    }
    pos += 9 + len;
  }
  return out;
}

}  // namespace sv
