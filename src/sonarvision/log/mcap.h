#pragma once
// MCAP files, written and read from the public specification (mcap.dev/spec): the magic, a
// Header, Schema and Channel records, Messages in Chunks (zstd-compressed through libzstd, or
// uncompressed) each followed by its Message Indexes, Data End with the data section's CRC-32,
// then the Summary (schemas, channels, statistics, chunk indexes, attachment indexes), the
// Summary Offsets and the Footer with the summary's CRC-32. Foxglove and the @mcap tools read
// what McapWriter writes; McapReader reads it back (and anything else that follows the
// specification) for `log info` and `log replay`, validating every CRC and bound.
//
// McapWriter writes to a temporary file beside the target and renames it on Close(): an
// interrupted run leaves the previous file or a complete new one, never a torn one. In place
// (McapWriterOptions::in_place, as run logs are written), it writes the target itself and
// hands every chunk to the system as it completes: a killed process leaves a file readable up
// to its last completed chunk, which McapReader's prefix mode reads and `log recover` indexes.
//
// @code
//   McapWriter w("run.mcap", {});
//   const auto schema = w.AddSchema("sv.DriveCommand", "jsonschema", R"({"type":"object"})");
//   const auto ch = w.AddChannel("/cmd_vel", schema, "json");
//   w.Write(ch, t_ns, R"({"forward_mps":0.3,"turn_radps":0})");
//   w.Close();
// @endcode

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sonarvision/core/error.h"

struct ZSTD_CCtx_s;  // libzstd's compression context (zstd.h)

namespace sv {

/// A malformed, truncated or foreign file; the message names the file, the offset and the rule.
class McapError : public InputError {
 public:
  using InputError::InputError;
};

enum class McapCompression { kNone, kZstd };

struct McapWriterOptions {
  std::string profile;  ///< "" (our JSON channels) or e.g. "ros1"
  std::string library = "sonarvision 0.1.0";
  std::size_t chunk_size = 1 << 20;  ///< uncompressed bytes per chunk before it is closed
  McapCompression compression = McapCompression::kZstd;
  int zstd_level = 3;
  /// The writer asks the system to put the file on disk (fdatasync) each time this many bytes
  /// were written, so the fsync at Close() has only the tail left (0: only at Close()).
  std::size_t sync_bytes = 1 << 20;
  /// Write the target itself, each completed chunk flushed to the system at once (it survives
  /// a SIGKILL); without Close() the completed chunks stay. Otherwise a temporary file.
  bool in_place = false;
};

struct McapWriterStats {
  std::uint64_t messages = 0, chunks = 0, bytes = 0, attachments = 0;
};

class McapWriter {
 public:
  /// Throws McapError naming the path when the temporary file cannot be created.
  McapWriter(std::filesystem::path path, McapWriterOptions options);
  /// Without Close(), the temporary file is removed (the target is left as it was).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(const std::string& topic, std::uint16_t schema_id,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  void Write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data);
  void Write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);
  void Attach(const std::string& name, const std::string& media_type, std::string_view data,
              std::uint64_t log_time_ns);
  /// Closes the open chunk at once (it is written and, in place, flushed to the system).
  void FinishChunk();
  /// Finishes the file (summary, footer), syncs it and renames it into place.
  void Close();
  const McapWriterStats& stats() const { return stats_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed, uncompressed;
    std::string compression;
  };
  struct AttachmentIndexEntry {
    std::uint64_t offset, length, log_time_ns, size;
    std::string name, media_type;
  };
  struct ZstdFree {
    void operator()(ZSTD_CCtx_s* c) const;
  };
  void Emit(const std::string& record);  // to the file, counted in the data CRC
  void FlushChunk();
  /// The open chunk's records as stored: compressed into body_ (naming the compression), or
  /// chunk_records_ itself when uncompressed.
  const std::string& CompressChunk(std::string* compression);
  void EmitMessageIndexes(ChunkIndexEntry* e);  // the open chunk's, after the chunk
  std::string StatisticsRecord() const;
  std::vector<std::string> ChunkIndexRecords() const;
  std::vector<std::string> AttachmentIndexRecords() const;
  void EmitSummaryAndFooter();

  std::filesystem::path path_, tmp_;
  McapWriterOptions options_;
  std::ofstream out_;
  std::unique_ptr<ZSTD_CCtx_s, ZstdFree> zstd_;  // one compression context for every chunk
  std::string body_;                             // the compressed chunk (capacity kept)
  int sync_fd_ = -1;  // the temporary file, for fdatasync (ofstream has no descriptor)
  std::uint64_t offset_ = 0, synced_offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool closed_ = false;
  std::vector<std::string> schema_records_, channel_records_;
  std::vector<std::uint32_t> sequence_;        // by channel id
  std::vector<std::uint64_t> channel_counts_;  // by channel id
  std::uint64_t first_ns_ = UINT64_MAX, last_ns_ = 0;
  // The open chunk.
  std::string chunk_records_;
  std::uint64_t chunk_start_ns_ = UINT64_MAX, chunk_end_ns_ = 0;
  struct IndexEntry {  // a Message Index entry, laid out as in the file (little-endian host)
    std::uint64_t log_time_ns, offset;
  };
  static constexpr std::size_t kMessageHead = 31;     // opcode, length, the fields before the data
  std::vector<std::vector<IndexEntry>> chunk_index_;  // by channel id
  std::vector<std::uint16_t> chunk_channels_;         // those with entries in the open chunk
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::vector<AttachmentIndexEntry> attachment_indexes_;
  McapWriterStats stats_;
};

struct McapChannelInfo {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding, schema_name, schema_encoding, schema_data;
  std::map<std::string, std::string> metadata;
  std::uint64_t messages = 0;
};

struct McapFileInfo {
  std::string profile, library;
  std::vector<McapChannelInfo> channels;
  std::uint64_t messages = 0, chunks = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  std::vector<std::string> compressions, attachments;
  bool summary = false;  ///< the file has a summary section (its CRC checked)
  /// Prefix mode: false when the file is torn or damaged; `problem` then says where and why
  /// (file: offset N: ...), and everything above describes the first `readable_bytes`.
  bool complete = true;
  std::string problem;
  std::uint64_t readable_bytes = 0, file_bytes = 0;
};

struct McapAttachment {
  std::string name, media_type, data;
  std::uint64_t log_time_ns = 0;
};

/// kWhole: a file that is not whole and sound throws. kPrefix: the file is read up to its
/// first torn or damaged record (a chunk counts whole or not at all) and info() says so.
enum class McapReadMode { kWhole, kPrefix };

struct McapMessageView {
  const McapChannelInfo* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;
};

/// Reads a whole file (at most 4 GiB) and checks it: the magic at both ends, record lengths
/// within their parents, the footer's summary CRC, the data section's CRC, every chunk's CRC
/// after decompression, messages referring to known channels, and the summary's counts against
/// the messages found. Throws McapError.
class McapReader {
 public:
  explicit McapReader(const std::filesystem::path& path, McapReadMode mode = McapReadMode::kWhole);
  /// The same checks on bytes in memory; `name` stands for the file in messages.
  McapReader(std::string bytes, std::string name, McapReadMode mode = McapReadMode::kWhole);
  const McapFileInfo& info() const { return info_; }
  /// Every message in file order.
  void ForEachMessage(const std::function<void(const McapMessageView&)>& f) const;
  std::optional<std::string> Attachment(const std::string& name) const;
  /// Every attachment of the readable part, in file order.
  std::vector<McapAttachment> Attachments() const;

 private:
  void Scan(const std::function<void(const McapMessageView&)>* f, McapFileInfo* info,
            std::map<std::uint16_t, McapChannelInfo>* channels) const;
  void Check();
  void CheckWhole();
  McapReadMode mode_;
  std::string name_;
  std::string bytes_;
  McapFileInfo info_;
  std::map<std::uint16_t, McapChannelInfo> channels_;
};

/// The CRC-32 (IEEE, as zlib) of bytes, continuing from `crc`.
std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace sv
