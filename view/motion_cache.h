// What the viewer keeps of the motions it has sent, so that playing an item again, or on another body, does not
// redo the work: per item its motion on the standard skeleton, and the replies made from it (the GLB per body,
// the joint positions). Bounded by bytes, least recently used dropped first; one LibraryApi owns it and calls it
// under its mutex.
#pragma once

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <utility>

namespace mw::view {

template <class Value>
class BoundedCache {
 public:
  explicit BoundedCache(size_t capacity_bytes) : capacity_bytes_(capacity_bytes) {}

  // The value kept under `key` (now the most recently used), or null.
  std::shared_ptr<const Value> find(const std::string& key) {
    const auto found = index_.find(key);
    if (found == index_.end()) return nullptr;
    entries_.splice(entries_.begin(), entries_, found->second);
    return found->second->value;
  }

  // Keeps `value` (of `bytes` bytes) under `key`, dropping the least recently used entries to stay within the
  // capacity; a value larger than the whole capacity is not kept.
  void insert(const std::string& key, std::shared_ptr<const Value> value, size_t bytes) {
    erase(key);
    if (bytes > capacity_bytes_) return;
    while (!entries_.empty() && used_bytes_ + bytes > capacity_bytes_) {
      used_bytes_ -= entries_.back().bytes;
      index_.erase(entries_.back().key);
      entries_.pop_back();
    }
    entries_.push_front(Entry{key, std::move(value), bytes});
    index_[key] = entries_.begin();
    used_bytes_ += bytes;
  }

  void erase(const std::string& key) {
    const auto found = index_.find(key);
    if (found == index_.end()) return;
    used_bytes_ -= found->second->bytes;
    entries_.erase(found->second);
    index_.erase(found);
  }

  // Drops every entry whose key starts with `prefix`.
  void erase_prefix(const std::string& prefix) {
    for (auto it = index_.lower_bound(prefix); it != index_.end() && it->first.rfind(prefix, 0) == 0;) {
      used_bytes_ -= it->second->bytes;
      entries_.erase(it->second);
      it = index_.erase(it);
    }
  }

  void clear() {
    entries_.clear();
    index_.clear();
    used_bytes_ = 0;
  }

  size_t used_bytes() const { return used_bytes_; }
  size_t capacity_bytes() const { return capacity_bytes_; }
  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const Value> value;
    size_t bytes = 0;
  };
  size_t capacity_bytes_;
  size_t used_bytes_ = 0;
  std::list<Entry> entries_;  // most recently used first
  std::map<std::string, typename std::list<Entry>::iterator> index_;
};

}  // namespace mw::view
