#include "graph/cache.hpp"

namespace fg::graph {

ValuePtr Cache::find(const Hash128& key) {
  std::lock_guard lock(mutex_);
  auto it = index_.find(key);
  if (it == index_.end()) {
    ++stats_.misses;
    return nullptr;
  }
  ++stats_.hits;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->value;
}

void Cache::insert(const Hash128& key, ValuePtr value) {
  if (!value) return;
  std::lock_guard lock(mutex_);
  const std::size_t size = value->byte_size();
  if (size > limit_) return;
  if (auto it = index_.find(key); it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    return;  // same key means same content: keep the stored value
  }
  if (uses_[value.get()]++ == 0) stats_.bytes += size;
  lru_.push_front(Entry{key, std::move(value)});
  index_.emplace(key, lru_.begin());
  ++stats_.insertions;
  evict_to_limit();
}

void Cache::release(const Value* value) {
  auto it = uses_.find(value);
  if (--it->second == 0) {
    stats_.bytes -= value->byte_size();
    uses_.erase(it);
  }
}

void Cache::evict_to_limit() {
  while (stats_.bytes > limit_ && !lru_.empty()) {
    Entry& victim = lru_.back();
    release(victim.value.get());
    index_.erase(victim.key);
    lru_.pop_back();
    ++stats_.evictions;
  }
}

void Cache::set_limit(std::size_t limit_bytes) {
  std::lock_guard lock(mutex_);
  limit_ = limit_bytes;
  evict_to_limit();
}

void Cache::clear() {
  std::lock_guard lock(mutex_);
  lru_.clear();
  index_.clear();
  uses_.clear();
  stats_.bytes = 0;
}

CacheStats Cache::stats() const {
  std::lock_guard lock(mutex_);
  CacheStats s = stats_;
  s.entries = index_.size();
  s.limit = limit_;
  return s;
}

void Cache::reset_counters() {
  std::lock_guard lock(mutex_);
  stats_.hits = stats_.misses = stats_.insertions = stats_.evictions = 0;
}

}  // namespace fg::graph
