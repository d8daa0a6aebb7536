// Values that flow on wires: immutable, shared by pointer, each with a type name, a content hash
// (computed lazily, once) and an approximate byte size for the cache's memory limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "graph/hash.hpp"

namespace fg::graph {

class Value {
 public:
  virtual ~Value() = default;
  Value(const Value&) = delete;
  Value& operator=(const Value&) = delete;

  // The registered port type name, e.g. "Double" or "Mesh".
  virtual std::string_view type() const = 0;
  // Approximate heap + inline footprint; the cache's limit counts these.
  virtual std::size_t byte_size() const = 0;
  // Content hash, computed on first use (large meshes are hashed only if a key needs them).
  Hash128 hash() const;

 protected:
  Value() = default;

 private:
  virtual Hash128 compute_hash() const = 0;

  mutable std::once_flag hash_once_;
  mutable Hash128 hash_;
};

using ValuePtr = std::shared_ptr<const Value>;

// How a C++ type becomes a wire type. Specialise for each type carried on wires:
//   template <> struct fg::graph::ValueTraits<fg::Mesh> {
//     static constexpr std::string_view name = "Mesh";
//     static void hash(Hasher& h, const fg::Mesh& m);          // feed every byte that matters
//     static std::size_t byte_size(const fg::Mesh& m);
//   };
// and register the type name once with Registry::register_type<fg::Mesh>(doc).
template <class T>
struct ValueTraits;

// The content hash of a wire value holding `data`: its type name, then ValueTraits<T>::hash.
template <class T>
Hash128 content_hash(const T& data) {
  Hasher h;
  h.string(ValueTraits<T>::name);
  ValueTraits<T>::hash(h, data);
  return h.finish();
}

template <class T>
class TypedValue final : public Value {
 public:
  explicit TypedValue(T data) : data_(std::move(data)) {}
  const T& get() const { return data_; }

  std::string_view type() const override { return ValueTraits<T>::name; }
  std::size_t byte_size() const override {
    return sizeof(*this) + ValueTraits<T>::byte_size(data_);
  }

 private:
  Hash128 compute_hash() const override { return content_hash(data_); }

  T data_;
};

template <class T>
ValuePtr make_value(T data) {
  return std::make_shared<const TypedValue<T>>(std::move(data));
}

// The payload of `value` as T, or nullptr if it holds another type.
template <class T>
const T* value_if(const Value& value) {
  if (value.type() != ValueTraits<T>::name) return nullptr;
  return &static_cast<const TypedValue<T>&>(value).get();
}

namespace detail {
// The deleter of a shared_payload pointer: it keeps the wire value alive (letting it go when the
// last pointer to the payload does) and, read back with std::get_deleter, names it.
struct WireValueOwner {
  ValuePtr value;
  void operator()(const void*) { value.reset(); }
};
}  // namespace detail

// The payload of wire value `value` as an owning pointer (no copy), or null if it holds another
// type. A value built around it (a stage result keeping its source frames) hashes it with
// payload_hash, by the wire value's own hash: computed once per wire value, however many values
// share it.
template <class T>
std::shared_ptr<const T> shared_payload(ValuePtr value) {
  const T* payload = value ? value_if<T>(*value) : nullptr;
  if (!payload) return nullptr;
  return std::shared_ptr<const T>(payload, detail::WireValueOwner{std::move(value)});
}

// content_hash(*payload) (payload not null): the hash of the wire value it was shared from
// where shared_payload made it (copies and aliases to the whole payload included), else hashed
// here. A pointer aliased to a part of a payload is hashed here, as the part it points at.
template <class T>
Hash128 payload_hash(const std::shared_ptr<const T>& payload) {
  const auto* owner = std::get_deleter<detail::WireValueOwner>(payload);
  if (owner && owner->value && value_if<T>(*owner->value) == payload.get())
    return owner->value->hash();
  return content_hash(*payload);
}

// Built-in wire types. "Any" is not a value type: a port of type Any accepts every type.
inline constexpr std::string_view kAnyType = "Any";

template <>
struct ValueTraits<bool> {
  static constexpr std::string_view name = "Bool";
  static void hash(Hasher& h, bool v) { h.boolean(v); }
  static std::size_t byte_size(bool) { return 0; }
};
template <>
struct ValueTraits<std::int64_t> {
  static constexpr std::string_view name = "Int";
  static void hash(Hasher& h, std::int64_t v) { h.i64(v); }
  static std::size_t byte_size(std::int64_t) { return 0; }
};
template <>
struct ValueTraits<double> {
  static constexpr std::string_view name = "Double";
  static void hash(Hasher& h, double v) { h.f64(v); }
  static std::size_t byte_size(double) { return 0; }
};
template <>
struct ValueTraits<std::string> {
  static constexpr std::string_view name = "String";
  static void hash(Hasher& h, const std::string& v) { h.string(v); }
  static std::size_t byte_size(const std::string& v) { return v.capacity(); }
};
template <>
struct ValueTraits<std::vector<double>> {
  static constexpr std::string_view name = "Doubles";
  static void hash(Hasher& h, const std::vector<double>& v) {
    h.u64(v.size());
    for (double x : v) h.f64(x);
  }
  static std::size_t byte_size(const std::vector<double>& v) {
    return v.capacity() * sizeof(double);
  }
};

}  // namespace fg::graph
