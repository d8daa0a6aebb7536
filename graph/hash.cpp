#include "graph/hash.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace fg::graph {
namespace {

constexpr std::uint64_t kC1 = 0x87C37B91114253D5ull;
constexpr std::uint64_t kC2 = 0x4CF5AD432745937Full;

constexpr std::uint64_t rotl(std::uint64_t x, int r) {
  return (x << r) | (x >> (64 - r));
}

constexpr std::uint64_t fmix(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xFF51AFD7ED558CCDull;
  k ^= k >> 33;
  k *= 0xC4CEB9FE1A85EC53ull;
  k ^= k >> 33;
  return k;
}

std::uint64_t load64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace

std::string Hash128::to_hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[15 - i] = kDigits[(high >> (4 * i)) & 0xF];
    out[31 - i] = kDigits[(low >> (4 * i)) & 0xF];
  }
  return out;
}

void Hasher::block(const unsigned char* p) {
  std::uint64_t k1 = load64(p), k2 = load64(p + 8);
  k1 *= kC1;
  k1 = rotl(k1, 31);
  k1 *= kC2;
  h1_ ^= k1;
  h1_ = rotl(h1_, 27);
  h1_ += h2_;
  h1_ = h1_ * 5 + 0x52DCE729;
  k2 *= kC2;
  k2 = rotl(k2, 33);
  k2 *= kC1;
  h2_ ^= k2;
  h2_ = rotl(h2_, 31);
  h2_ += h1_;
  h2_ = h2_ * 5 + 0x38495AB5;
}

Hasher& Hasher::bytes(const void* data, std::size_t size) {
  // An empty vector's data() may be null, and memcpy from null is undefined even for 0 bytes.
  if (size == 0) return *this;
  auto p = static_cast<const unsigned char*>(data);
  total_ += size;
  if (tail_size_ > 0) {
    const std::size_t take = std::min(size, sizeof tail_ - tail_size_);
    std::memcpy(tail_ + tail_size_, p, take);
    tail_size_ += take;
    p += take;
    size -= take;
    if (tail_size_ < sizeof tail_) return *this;
    block(tail_);
    tail_size_ = 0;
  }
  for (; size >= 16; p += 16, size -= 16) block(p);
  std::memcpy(tail_, p, size);
  tail_size_ = size;
  return *this;
}

Hasher& Hasher::f64(double v) {
  if (v == 0.0) v = 0.0;
  if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
  return bytes(&v, sizeof v);
}

Hasher& Hasher::string(std::string_view s) {
  u64(s.size());
  return bytes(s.data(), s.size());
}

Hash128 Hasher::finish() const {
  // Finish a copy so a Hasher can keep streaming after an intermediate finish().
  std::uint64_t h1 = h1_, h2 = h2_;
  unsigned char tail[16] = {};
  std::memcpy(tail, tail_, tail_size_);
  std::uint64_t k1 = load64(tail), k2 = load64(tail + 8);
  if (tail_size_ > 8) {
    k2 *= kC2;
    k2 = rotl(k2, 33);
    k2 *= kC1;
    h2 ^= k2;
  }
  if (tail_size_ > 0) {
    k1 *= kC1;
    k1 = rotl(k1, 31);
    k1 *= kC2;
    h1 ^= k1;
  }
  h1 ^= total_;
  h2 ^= total_;
  h1 += h2;
  h2 += h1;
  h1 = fmix(h1);
  h2 = fmix(h2);
  h1 += h2;
  h2 += h1;
  return {h1, h2};
}

}  // namespace fg::graph
