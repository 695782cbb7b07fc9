// RecordFile: an append-only file of checksummed records, the framing of the planner's
// journals and snapshots.
//
// Layout: an 8-byte magic naming the kind of file, then records, each
//   uint32 length (little-endian) | uint32 CRC-32C of the payload | payload (length bytes)
// Append() writes a record and, when the file syncs, fdatasync()s it before it returns, so
// a record Append() returned true for is on disk (the planner acknowledges a change only
// after that). Read() returns the records up to the first one that is cut short or fails
// its checksum — the torn tail a crash in the middle of a write leaves — and says where
// that tail starts, so the caller can log it and truncate it away.
//
// Not thread-safe; a session's journal is written under the session's mutex.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace save::planner {

/* CRC-32C (Castagnoli), the checksum of iSCSI, ext4 and LevelDB: with the CPU's crc32
   instruction where it has one (SSE 4.2), 8 bytes a step, else a table. */
uint32_t Crc32c(std::string_view bytes, uint32_t crc = 0);

/* Reads a record file one record at a time into a buffer it reuses, so a journal of
   hundreds of megabytes costs the memory of its largest record, not of the file.

     RecordReader reader;
     if (!reader.Open(path, "SAVEJNL1", &error)) ...
     for (std::string_view record; reader.Next(&record);) Apply(record);
     if (!reader.tail_problem().empty()) ...   // torn or corrupt from valid_bytes() on */
class RecordReader {
 public:
  RecordReader() = default;
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  /* false with `error` when the file cannot be read or its magic is not `magic`. */
  bool Open(const std::string& path, std::string_view magic, std::string* error);
  /* The next whole, checksummed record (valid until the next call); false at the end of
     the file or at a torn or corrupt record. */
  bool Next(std::string_view* payload);
  /* Why Next stopped before the end of the file; empty when it did not. */
  const std::string& tail_problem() const { return tail_problem_; }
  /* The magic and the whole records read so far. */
  uint64_t valid_bytes() const { return valid_; }
  uint64_t file_bytes() const { return file_bytes_; }

 private:
  bool ReadExactly(char* out, size_t n, size_t* got);
  int fd_ = -1;
  std::string buffer_;
  uint64_t valid_ = 0, file_bytes_ = 0;
  std::string tail_problem_;
};

class RecordFile {
 public:
  static constexpr uint32_t kMaxRecordBytes = 1u << 30;   // what a reader accepts
  RecordFile() = default;
  ~RecordFile();
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  RecordFile(RecordFile&& other) noexcept { *this = std::move(other); }
  RecordFile& operator=(RecordFile&& other) noexcept {
    if (this != &other) {
      Close();
      fd_ = other.fd_;
      sync_ = other.sync_;
      size_ = other.size_;
      path_ = std::move(other.path_);
      other.fd_ = -1;
    }
    return *this;
  }

  /* Creates (or truncates) `path` with `magic` (8 bytes); false with `error`. */
  bool Create(const std::string& path, std::string_view magic, bool sync, std::string* error);
  /* Opens an existing file for appending at byte `end` (what Read found valid): bytes past
     it are cut off first. */
  bool OpenForAppend(const std::string& path, uint64_t end, bool sync, std::string* error);
  bool Append(std::string_view payload, std::string* error);
  uint64_t size() const { return size_; }
  void Close();

  struct Contents {
    std::vector<std::string> records;
    uint64_t valid_bytes = 0;   // magic plus the whole, checksummed records
    uint64_t file_bytes = 0;    // what the file holds; more than valid_bytes = a torn tail
    std::string tail_problem;   // why reading stopped before the end, empty when it did not
  };
  /* Reads a whole file; false with `error` when it cannot be read or its magic is not
     `magic`. A torn tail is not an error: see Contents. */
  static bool Read(const std::string& path, std::string_view magic, Contents* contents, std::string* error);
  /* The same from bytes in memory; false when the magic is not `magic`. */
  static bool Parse(std::string_view bytes, std::string_view magic, Contents* contents);

 private:
  int fd_ = -1;
  bool sync_ = true;
  uint64_t size_ = 0;
  std::string path_;
};

/* Makes the entries of directory `dir` (a rename, a new file) durable. */
bool SyncDirectory(const std::string& dir, std::string* error);
/* Writes `bytes` to `path` durably: a temporary file, fdatasync, rename, directory sync. */
bool WriteFileAtomically(const std::string& path, std::string_view bytes, bool sync, std::string* error);

}  // namespace save::planner
