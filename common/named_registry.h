// NamedRegistry: plug-ins looked up by name (the planner's strategies and gain metrics).
//
// Names are what requests and flags carry: 1-32 of a-z, 0-9 and '-', neither first nor
// last. The first registered entry is the default, found by the empty name. Entries are
// never removed and never move, so the pointers Find hands out stay valid.
//
// Thread-safety: every method may be called concurrently.
#pragma once

#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace save {

/* Whether `name` is a valid plug-in name; `what` ("strategy") starts the error. */
inline bool CheckPluginName(const std::string& what, const std::string& name, std::string* error) {
  bool ok = !name.empty() && name.size() <= 32 && name.front() != '-' && name.back() != '-';
  for (const char c : name) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-');
  if (!ok) *error = what + " name '" + name + "' must be 1-32 of a-z, 0-9 and '-', not starting or ending with '-'";
  return ok;
}

/* T has a `std::string name`. */
template <class T>
class NamedRegistry {
 public:
  explicit NamedRegistry(std::string what) : what_(std::move(what)) {}

  /* false with `error` for a bad or taken name. */
  bool Add(T entry, std::string* error) {
    if (!CheckPluginName(what_, entry.name, error)) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const T& e : entries_) {
      if (e.name == entry.name) {
        *error = what_ + " '" + entry.name + "' is registered already";
        return false;
      }
    }
    entries_.push_back(std::move(entry));
    return true;
  }
  /* The entry of that name; the empty name is the first registered. Null when unknown. */
  const T* Find(const std::string& name) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.empty()) return nullptr;
    if (name.empty()) return &entries_.front();
    for (const T& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  /* In registration order. */
  std::vector<const T*> All() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<const T*> all;
    for (const T& e : entries_) all.push_back(&e);
    return all;
  }
  /* "a, b, c". */
  std::string Names() const {
    std::string names;
    for (const T* e : All()) names += (names.empty() ? "" : ", ") + e->name;
    return names;
  }

 private:
  const std::string what_;
  mutable std::mutex mutex_;
  std::deque<T> entries_;   // a deque: adding never moves an entry
};

}  // namespace save
