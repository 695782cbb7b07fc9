// Process-wide logging to stderr: one line per call, with a UTC timestamp and a level.
//
// Thread-safe: a mutex serialises the writes so lines from gRPC worker threads never
// interleave. Messages below the threshold set with SetLogLevel are dropped.
//
//   SAVE_LOG(kInfo) << "listening on " << address;
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace save {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
/* Parses "debug", "info", "warning" or "error"; false if the name is none of them. */
bool ParseLogLevel(std::string_view name, LogLevel* level);
/* Writes one line; control characters in `message` (a newline a client put in an id, say)
   are written as \xNN, so every line the log holds is one the program wrote. */
void WriteLogLine(LogLevel level, const std::string& message);
/* `text` with each control character (below 0x20, and 0x7f) as \xNN. */
std::string EscapeControl(std::string_view text);

/* Collects one line and writes it when destroyed. */
class LogLine {
 public:
  explicit LogLine(LogLevel level) : level_(level) {}
  LogLine(const LogLine&) = delete;
  LogLine& operator=(const LogLine&) = delete;
  ~LogLine() { WriteLogLine(level_, stream_.str()); }
  template <typename T>
  LogLine& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  LogLevel level_;
  std::ostringstream stream_;
};

}  // namespace save

// A one-pass loop rather than if/else, so the macro is safe inside an unbraced if.
#define SAVE_LOG(level)                                                              \
  for (bool save_log_on_ = ::save::LogLevel::level >= ::save::GetLogLevel(); save_log_on_; \
       save_log_on_ = false)                                                         \
  ::save::LogLine(::save::LogLevel::level)
