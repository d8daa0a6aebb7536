// Content-addressed output cache: key = hash of (node type, type version, parameters, input
// value hashes, output name). A key never goes stale, so one cache may serve many graphs and
// evaluations at once. Memory-limited with least-recently-used eviction; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <unordered_map>

#include "graph/hash.hpp"
#include "graph/value.hpp"

namespace fg::graph {

struct CacheStats {
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t insertions = 0;
  std::uint64_t evictions = 0;
  std::size_t entries = 0;
  std::size_t bytes = 0;  // distinct values held (a value cached under two keys counts once)
  std::size_t limit = 0;
};

class Cache {
 public:
  static constexpr std::size_t kDefaultLimit = std::size_t(1) << 30;  // 1 GiB

  explicit Cache(std::size_t limit_bytes = kDefaultLimit) : limit_(limit_bytes) {}

  // The value stored under key (now most recently used), or null; counts a hit or a miss.
  ValuePtr find(const Hash128& key);
  // Stores value under key and evicts least-recently-used entries until within the limit. A
  // value larger than the whole limit is not kept (the caller still has it).
  void insert(const Hash128& key, ValuePtr value);

  void set_limit(std::size_t limit_bytes);
  void clear();
  CacheStats stats() const;
  void reset_counters();  // hits, misses, insertions, evictions back to 0

 private:
  struct Entry {
    Hash128 key;
    ValuePtr value;
  };
  void release(const Value* value);
  void evict_to_limit();

  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<Hash128, std::list<Entry>::iterator, Hash128Hasher> index_;
  std::unordered_map<const Value*, std::size_t> uses_;  // keys per distinct value
  std::size_t limit_;
  CacheStats stats_;
};

}  // namespace fg::graph
