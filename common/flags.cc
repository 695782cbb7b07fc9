#include "common/flags.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace save {
namespace {

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(value)) return false;
  *out = value;
  return true;
}

bool ParseInt(const std::string& text, int64_t* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *out = value;
  return true;
}

std::string FormatDouble(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

FlagParser::FlagParser(std::string program, std::string summary, std::string synopsis)
    : program_(std::move(program)), summary_(std::move(summary)), synopsis_(std::move(synopsis)) {}

void FlagParser::AddString(const std::string& name, std::string* target,
                           const std::string& value_name, const std::string& help) {
  flags_.push_back({name, value_name, help, target->empty() ? "" : *target,
                    [target](const std::string& text) {
                      *target = text;
                      return true;
                    }});
}

void FlagParser::AddDouble(const std::string& name, double* target, const std::string& value_name,
                           const std::string& help) {
  flags_.push_back({name, value_name, help, FormatDouble(*target),
                    [target](const std::string& text) { return ParseDouble(text, target); }});
}

void FlagParser::AddInt(const std::string& name, int64_t* target, const std::string& value_name,
                        const std::string& help) {
  flags_.push_back({name, value_name, help, std::to_string(*target),
                    [target](const std::string& text) { return ParseInt(text, target); }});
}

void FlagParser::AddBool(const std::string& name, bool* target, const std::string& help) {
  flags_.push_back({name, "", help, *target ? "true" : "",
                    [target](const std::string& text) {
                      if (text == "true" || text == "1") *target = true;
                      else if (text == "false" || text == "0") *target = false;
                      else return false;
                      return true;
                    }});
}

FlagParser::Flag* FlagParser::Find(const std::string& name) {
  for (Flag& flag : flags_) {
    if (flag.name == name) return &flag;
  }
  return nullptr;
}

FlagParser::Result FlagParser::Parse(int argc, const char* const* argv, int first) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") return Result::kHelp;
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      if (positional_name_.empty()) {
        error_ = "unexpected argument '" + arg + "'";
        return Result::kError;
      }
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    Flag* flag = Find(name);
    if (flag == nullptr) {
      error_ = "unknown flag '--" + name + "'";
      return Result::kError;
    }
    if (flag->value_name.empty()) {
      if (!has_value) value = "true";
    } else if (!has_value) {
      if (i + 1 >= argc) {
        error_ = "flag '--" + name + "' needs a value (" + flag->value_name + ")";
        return Result::kError;
      }
      value = argv[++i];
    }
    if (!flag->assign(value)) {
      error_ = "flag '--" + name + "': cannot use '" + value + "' as " +
               (flag->value_name.empty() ? std::string("true/false") : flag->value_name);
      return Result::kError;
    }
    set_.insert(name);
  }
  return Result::kOk;
}

int FlagParser::ParseOrExit(int argc, const char* const* argv, int first) {
  switch (Parse(argc, argv, first)) {
    case Result::kOk: return -1;
    case Result::kHelp:
      std::cout << Usage();
      return 0;
    case Result::kError:
      std::cerr << program_ << ": " << error_ << "\n\n" << Usage();
      return 2;
  }
  return 2;
}

int FlagParser::UsageError(const std::string& message) const {
  std::cerr << program_ << ": " << message << " (see " << program_ << " --help)\n";
  return 2;
}

std::string FlagParser::Usage() const {
  std::ostringstream out;
  out << "usage: " << program_ << " " << synopsis_ << "\n\n" << summary_ << "\n\nflags:\n";
  for (const Flag& flag : flags_) {
    std::string left = "  --" + flag.name;
    if (!flag.value_name.empty()) left += " " + flag.value_name;
    out << left;
    out << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << flag.help;
    // A help text that states its default in words ("default: none", "default 640") is not
    // followed by the raw value as well.
    if (!flag.default_text.empty() && flag.help.find("(default") == std::string::npos) {
      out << " (default: " << flag.default_text << ")";
    }
    out << "\n";
  }
  out << "  --help" << std::string(22, ' ') << "show this help and exit\n";
  if (!epilog_.empty()) out << "\n" << epilog_;
  if (!epilog_.empty() && epilog_.back() != '\n') out << "\n";
  return out.str();
}

}  // namespace save
