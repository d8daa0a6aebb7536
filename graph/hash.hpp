// Content hashes for values and cache keys: 128 bits, so accidental collisions between cached
// outputs are negligible even for caches holding millions of entries over a long session.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace fg::graph {

struct Hash128 {
  std::uint64_t low = 0;
  std::uint64_t high = 0;

  friend bool operator==(const Hash128&, const Hash128&) = default;
  friend auto operator<=>(const Hash128&, const Hash128&) = default;
  bool is_zero() const { return low == 0 && high == 0; }
  std::string to_hex() const;  // 32 lowercase hex digits, high word first
};

struct Hash128Hasher {
  std::size_t operator()(const Hash128& h) const noexcept {
    return static_cast<std::size_t>(h.low ^ (h.high * 0x9E3779B97F4A7C15ull));
  }
};

// Streaming 128-bit hash. The mixing is MurmurHash3-x64-128's (two 64-bit lanes, 16-byte
// blocks, fmix64 finaliser) fed incrementally; not cryptographic, but every byte affects both
// lanes. Appended items are self-delimiting where it matters (strings carry their length) so
// ("ab","c") and ("a","bc") differ.
class Hasher {
 public:
  Hasher& bytes(const void* data, std::size_t size);
  Hasher& u64(std::uint64_t v) { return bytes(&v, sizeof v); }
  Hasher& i64(std::int64_t v) { return bytes(&v, sizeof v); }
  Hasher& f64(double v);  // -0.0 and 0.0 hash alike, as do all NaNs
  Hasher& boolean(bool v) { return u64(v ? 1 : 0); }
  Hasher& string(std::string_view s);
  Hasher& hash(const Hash128& h) { return u64(h.low).u64(h.high); }
  // Raw bytes of a contiguous array of trivially copyable elements, preceded by its length.
  template <class T>
  Hasher& array(const T* data, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    u64(count);
    return bytes(data, count * sizeof(T));
  }
  template <class T>
  Hasher& array(const std::vector<T>& v) {
    return array(v.data(), v.size());
  }

  Hash128 finish() const;

 private:
  void block(const unsigned char* p);

  std::uint64_t h1_ = 0x243F6A8885A308D3ull;
  std::uint64_t h2_ = 0x13198A2E03707344ull;
  unsigned char tail_[16] = {};
  std::size_t tail_size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace fg::graph
