// Command-line flags for the project's programs: `--name value` or `--name=value`,
// boolean flags as `--name` (or `--name=false`), and `--help`.
//
// Each flag writes into a variable the caller owns; the variable's value before parsing
// is the default and is shown in the usage text. A flag given twice keeps the last value.
// Not thread-safe; parse once in main().
//
//   std::string listen = "127.0.0.1:50051";
//   FlagParser flags("save-planner", "the planning server");
//   flags.AddString("listen", &listen, "ADDR", "address to serve on");
//   if (int code = flags.ParseOrExit(argc, argv); code >= 0) return code;
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace save {

class FlagParser {
 public:
  enum class Result { kOk, kHelp, kError };

  /* @param program name shown in the usage line.
     @param summary one line saying what the program does.
     @param synopsis the argument part of the usage line, e.g. "[flags]". */
  FlagParser(std::string program, std::string summary, std::string synopsis = "[flags]");

  void AddString(const std::string& name, std::string* target, const std::string& value_name,
                 const std::string& help);
  void AddDouble(const std::string& name, double* target, const std::string& value_name,
                 const std::string& help);
  void AddInt(const std::string& name, int64_t* target, const std::string& value_name,
              const std::string& help);
  void AddBool(const std::string& name, bool* target, const std::string& help);
  /* Free text appended to the usage (examples, exit codes). */
  void SetEpilog(std::string epilog) { epilog_ = std::move(epilog); }
  /* Accept arguments that are not flags; they are returned by positional(). */
  void AllowPositional(const std::string& name) { positional_name_ = name; }

  /* Parses argv[first..argc). On kError, error() says what was wrong. */
  Result Parse(int argc, const char* const* argv, int first = 1);
  /* Parses; on --help prints the usage to stdout and returns 0, on an error prints the
     error and the usage to stderr and returns 2; returns -1 when the program goes on. */
  int ParseOrExit(int argc, const char* const* argv, int first = 1);

  const std::string& error() const { return error_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool WasSet(const std::string& name) const { return set_.count(name) > 0; }
  std::string Usage() const;
  /* For a check after parsing: prints "PROGRAM: message (see PROGRAM --help)" to stderr and
     returns 2, the usage-error exit code. */
  int UsageError(const std::string& message) const;

 private:
  struct Flag {
    std::string name;
    std::string value_name;  // empty for booleans
    std::string help;
    std::string default_text;
    std::function<bool(const std::string&)> assign;  // false when the text is malformed
  };
  Flag* Find(const std::string& name);

  std::string program_;
  std::string summary_;
  std::string synopsis_;
  std::string epilog_;
  std::string positional_name_;
  std::vector<Flag> flags_;
  std::vector<std::string> positional_;
  std::set<std::string> set_;
  std::string error_;
};

}  // namespace save
