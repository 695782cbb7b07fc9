// FieldError: why a value a caller gave is refused, and which field it was.
//
// The core's options validate themselves with it (`bool IsValid(FieldError* error) const`),
// so the rules live in one place: the gRPC services call IsValid on every request, and
// benchmarks and tests that call the core directly can meet the same rules by calling it
// (the core's functions assume valid options). A service turns it into INVALID_ARGUMENT
// naming the field.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace save {

struct FieldError {
  std::string field;     // as the API names it, e.g. "parameters.num_candidates"
  std::string problem;   // what is wrong, e.g. "must be in [3, 256] (got 2)"
  // kTooMuchWork: each value is fine but together they ask for more work than a call
  // may (a service answers RESOURCE_EXHAUSTED rather than INVALID_ARGUMENT).
  enum class Kind { kInvalid, kTooMuchWork } kind = Kind::kInvalid;
};

/* Shortest text of a number that reads back the same in most cases ("0.25", "1e+12"). */
inline std::string NumberText(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

/* A number to 4 significant digits, for reasons and logs ("1234", "0.4168"). */
inline std::string ShortNumberText(double v) {
  std::ostringstream out;
  out.precision(4);
  out << v;
  return out.str();
}

/* Sets `error` unless `value` is finite; returns whether it was. */
inline bool CheckFiniteValue(const std::string& field, double value, FieldError* error) {
  if (std::isfinite(value)) return true;
  *error = {field, "must be finite (got " + NumberText(value) + ")"};
  return false;
}

/* Sets `error` unless `value` is finite and lo <= value <= hi; returns whether it was. */
inline bool CheckRange(const std::string& field, double value, double lo, double hi, FieldError* error) {
  if (!CheckFiniteValue(field, value, error)) return false;
  if (value >= lo && value <= hi) return true;
  *error = {field, "must be in [" + NumberText(lo) + ", " + NumberText(hi) + "] (got " + NumberText(value) + ")"};
  return false;
}

/* Sets `error` unless `value` is finite and lo < value < hi; returns whether it was. */
inline bool CheckOpenRange(const std::string& field, double value, double lo, double hi, FieldError* error) {
  if (!CheckFiniteValue(field, value, error)) return false;
  if (value > lo && value < hi) return true;
  *error = {field, "must be in (" + NumberText(lo) + ", " + NumberText(hi) + ") (got " + NumberText(value) + ")"};
  return false;
}

}  // namespace save
