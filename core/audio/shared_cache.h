// SharedCache: immutable values built once per key and shared for the rest of the process (the
// CQT bases, the mel filter banks). Safe across threads; a value is built outside the lock, and
// if two threads build the same key the first one stored wins. The cache empties itself when it
// reaches `capacity` entries, which bounds its memory.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace choreo::audio {

template <typename Key, typename Value>
class SharedCache {
 public:
  explicit SharedCache(std::size_t capacity) : capacity_(capacity) {}

  // The value for `key`, from build() (returning std::shared_ptr<const Value>) the first time.
  template <typename Build>
  std::shared_ptr<const Value> Get(const Key& key, Build&& build) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = values_.find(key);
      if (it != values_.end()) return it->second;
    }
    std::shared_ptr<const Value> value = build();
    std::lock_guard<std::mutex> lock(mutex_);
    if (values_.size() >= capacity_) values_.clear();
    return values_.emplace(key, std::move(value)).first->second;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::map<Key, std::shared_ptr<const Value>> values_;
};

}  // namespace choreo::audio
