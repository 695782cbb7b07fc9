#include "server/store/record_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace save::planner {
namespace {

constexpr size_t kMagicBytes = 8;
constexpr size_t kHeaderBytes = 8;                  // length + CRC
constexpr uint32_t kMaxRecordBytes = RecordFile::kMaxRecordBytes;

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;   // reflected Castagnoli
    table[i] = c;
  }
  return table;
}

std::string Errno(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

bool WriteAll(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

void PutU32(char* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

uint32_t GetU32(const char* in) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t{static_cast<uint8_t>(in[i])} << (8 * i);
  return v;
}

}  // namespace

namespace {

uint32_t Crc32cTable(std::string_view bytes, uint32_t crc) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  for (const char c : bytes) crc = table[(crc ^ static_cast<uint8_t>(c)) & 0xFF] ^ (crc >> 8);
  return crc;
}

#if defined(__x86_64__)
/* The same polynomial in hardware: 8 bytes per instruction, some 20 times the table's
   speed (a journal of 500 MB was checked in 1.2 s with the table). */
__attribute__((target("sse4.2"))) uint32_t Crc32cHardware(std::string_view bytes, uint32_t crc) {
  const char* p = bytes.data();
  size_t n = bytes.size();
  uint64_t c = crc;
  for (; n >= 8; p += 8, n -= 8) {
    uint64_t word;
    std::memcpy(&word, p, 8);
    c = __builtin_ia32_crc32di(c, word);
  }
  uint32_t c32 = static_cast<uint32_t>(c);
  for (; n > 0; ++p, --n) c32 = __builtin_ia32_crc32qi(c32, static_cast<uint8_t>(*p));
  return c32;
}
#endif

}  // namespace

uint32_t Crc32c(std::string_view bytes, uint32_t crc) {
#if defined(__x86_64__)
  static const bool hardware = __builtin_cpu_supports("sse4.2");
  if (hardware) return ~Crc32cHardware(bytes, ~crc);
#endif
  return ~Crc32cTable(bytes, ~crc);
}

RecordReader::~RecordReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool RecordReader::ReadExactly(char* out, size_t n, size_t* got) {
  *got = 0;
  while (*got < n) {
    const ssize_t r = ::read(fd_, out + *got, n - *got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    *got += static_cast<size_t>(r);
  }
  return true;
}

bool RecordReader::Open(const std::string& path, std::string_view magic, std::string* error) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st;
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) {
    *error = Errno("cannot read", path);
    return false;
  }
  file_bytes_ = static_cast<uint64_t>(st.st_size);
  char head[kMagicBytes];
  size_t got = 0;
  if (!ReadExactly(head, kMagicBytes, &got) || std::string_view(head, kMagicBytes) != magic) {
    *error = "'" + path + "' is not a " + std::string(magic.substr(0, 7)) + " file (its first bytes differ)";
    return false;
  }
  valid_ = kMagicBytes;
  return true;
}

bool RecordReader::Next(std::string_view* payload) {
  if (fd_ < 0 || !tail_problem_.empty() || valid_ >= file_bytes_) return false;
  char header[kHeaderBytes];
  size_t got = 0;
  if (!ReadExactly(header, kHeaderBytes, &got)) {
    tail_problem_ = "a record header cut short";
    return false;
  }
  const uint32_t length = GetU32(header), crc = GetU32(header + 4);
  if (length > kMaxRecordBytes || file_bytes_ - valid_ - kHeaderBytes < length) {
    tail_problem_ = "a record cut short (" + std::to_string(length) + " bytes announced)";
    return false;
  }
  buffer_.resize(length);
  if (!ReadExactly(buffer_.data(), length, &got)) {
    tail_problem_ = "a record cut short (" + std::to_string(length) + " bytes announced)";
    return false;
  }
  if (Crc32c(buffer_) != crc) {
    tail_problem_ = "a record whose checksum does not match";
    return false;
  }
  valid_ += kHeaderBytes + length;
  *payload = buffer_;
  return true;
}

RecordFile::~RecordFile() { Close(); }

void RecordFile::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool RecordFile::Create(const std::string& path, std::string_view magic, bool sync, std::string* error) {
  Close();
  path_ = path;
  sync_ = sync;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd_ < 0) {
    *error = Errno("cannot create", path);
    return false;
  }
  if (magic.size() != kMagicBytes || !WriteAll(fd_, magic.data(), magic.size()) || (sync_ && ::fdatasync(fd_) != 0)) {
    *error = Errno("cannot write", path);
    Close();
    return false;
  }
  size_ = kMagicBytes;
  return true;
}

bool RecordFile::OpenForAppend(const std::string& path, uint64_t end, bool sync, std::string* error) {
  Close();
  path_ = path;
  sync_ = sync;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) {
    *error = Errno("cannot open", path);
    return false;
  }
  if (::ftruncate(fd_, static_cast<off_t>(end)) != 0 || ::lseek(fd_, static_cast<off_t>(end), SEEK_SET) < 0 ||
      (sync_ && ::fdatasync(fd_) != 0)) {
    *error = Errno("cannot cut the torn tail of", path);
    Close();
    return false;
  }
  size_ = end;
  return true;
}

bool RecordFile::Append(std::string_view payload, std::string* error) {
  if (fd_ < 0) {
    *error = "the journal is not open";
    return false;
  }
  if (payload.size() > kMaxRecordBytes) {
    *error = "a record of " + std::to_string(payload.size()) + " bytes is too large";
    return false;
  }
  char header[kHeaderBytes];
  PutU32(header, static_cast<uint32_t>(payload.size()));
  PutU32(header + 4, Crc32c(payload));
  if (!WriteAll(fd_, header, kHeaderBytes) || !WriteAll(fd_, payload.data(), payload.size()) ||
      (sync_ && ::fdatasync(fd_) != 0)) {
    *error = Errno("cannot write", path_);
    // Whatever part of the record reached the file is a torn tail: cut it, so the next
    // record does not follow garbage. If even that fails, no record may follow: the file
    // is closed and every later append fails.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0 || ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET) < 0) {
      Close();
    }
    return false;
  }
  size_ += kHeaderBytes + payload.size();
  return true;
}

bool RecordFile::Read(const std::string& path, std::string_view magic, Contents* contents, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot read '" + path + "'";
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!Parse(buffer.str(), magic, contents)) {
    *error = "'" + path + "' is not a " + std::string(magic.substr(0, 7)) + " file (its first bytes differ)";
    return false;
  }
  return true;
}

bool RecordFile::Parse(std::string_view bytes, std::string_view magic, Contents* contents) {
  *contents = Contents();
  contents->file_bytes = bytes.size();
  if (bytes.size() < kMagicBytes || bytes.substr(0, kMagicBytes) != magic) return false;
  size_t at = kMagicBytes;
  while (at < bytes.size()) {
    if (bytes.size() - at < kHeaderBytes) {
      contents->tail_problem = "a record header cut short";
      break;
    }
    const uint32_t length = GetU32(bytes.data() + at);
    const uint32_t crc = GetU32(bytes.data() + at + 4);
    if (length > kMaxRecordBytes || bytes.size() - at - kHeaderBytes < length) {
      contents->tail_problem = "a record cut short (" + std::to_string(length) + " bytes announced)";
      break;
    }
    const std::string_view payload = bytes.substr(at + kHeaderBytes, length);
    if (Crc32c(payload) != crc) {
      contents->tail_problem = "a record whose checksum does not match";
      break;
    }
    contents->records.emplace_back(payload);
    at += kHeaderBytes + length;
  }
  contents->valid_bytes = at;
  if (contents->tail_problem.empty()) contents->valid_bytes = bytes.size();
  return true;
}

bool SyncDirectory(const std::string& dir, std::string* error) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    *error = Errno("cannot sync the directory", dir);
    if (fd >= 0) ::close(fd);
    return false;
  }
  ::close(fd);
  return true;
}

bool WriteFileAtomically(const std::string& path, std::string_view bytes, bool sync, std::string* error) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    *error = Errno("cannot create", tmp);
    return false;
  }
  const bool written = WriteAll(fd, bytes.data(), bytes.size()) && (!sync || ::fdatasync(fd) == 0);
  ::close(fd);
  if (!written || std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = Errno("cannot write", path);
    std::remove(tmp.c_str());
    return false;
  }
  return !sync || SyncDirectory(std::filesystem::path(path).parent_path().string(), error);
}

}  // namespace save::planner
