#include <gtest/gtest.h>

#include "graph/cache.hpp"
#include "graph/error.hpp"
#include "graph/hash.hpp"
#include "graph/param.hpp"
#include "graph/value.hpp"

namespace fg::graph {
namespace {

TEST(GraphHash, StreamingEqualsOneShotAndFieldsAreDelimited) {
  const std::string text = "the quick brown fox jumps over the lazy dog, twice over";
  Hasher pieces;
  for (char c : text) pieces.bytes(&c, 1);
  EXPECT_EQ(pieces.finish(), Hasher().bytes(text.data(), text.size()).finish());
  EXPECT_NE(Hasher().string("ab").string("c").finish(), Hasher().string("a").string("bc").finish());
  EXPECT_NE(Hasher().finish(), Hasher().u64(0).finish());
  EXPECT_EQ(Hasher().f64(0.0).finish(), Hasher().f64(-0.0).finish());
  EXPECT_EQ(Hasher().u64(1).finish().to_hex().size(), 32u);
}

TEST(GraphValue, ContentHashAndTypeName) {
  const ValuePtr a = make_value(std::vector<double>{1, 2, 3});
  const ValuePtr b = make_value(std::vector<double>{1, 2, 3});
  const ValuePtr c = make_value(std::vector<double>{1, 2, 4});
  EXPECT_EQ(a->hash(), b->hash());
  EXPECT_NE(a->hash(), c->hash());
  EXPECT_EQ(a->type(), "Doubles");
  EXPECT_NE(make_value(1.0)->hash(), make_value(std::int64_t{1})->hash());  // type is hashed
  EXPECT_EQ(value_if<double>(*a), nullptr);
  EXPECT_GE(a->byte_size(), 3 * sizeof(double));
}

TEST(GraphCache, CountsHitsMissesAndBytesOncePerValue) {
  Cache cache;
  const ValuePtr v = make_value(std::vector<double>(100));
  cache.insert(Hash128{1, 1}, v);
  cache.insert(Hash128{2, 2}, v);  // same value under another key: bytes count once
  EXPECT_EQ(cache.find(Hash128{1, 1}), v);
  EXPECT_EQ(cache.find(Hash128{3, 3}), nullptr);
  const CacheStats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 1u);
  EXPECT_EQ(s.entries, 2u);
  EXPECT_EQ(s.bytes, v->byte_size());
  cache.set_limit(0);
  EXPECT_EQ(cache.stats().entries, 0u);
  EXPECT_EQ(cache.stats().bytes, 0u);
  EXPECT_EQ(cache.stats().evictions, 2u);
}

// Numbers print as typed: the shortest text that parses back to the same double.
TEST(GraphParam, NumbersFormatAsTheShortestRoundTrip) {
  EXPECT_EQ(format_param(ParamValue(0.1)), "0.1");
  EXPECT_EQ(format_param(ParamValue(1e-6)), "1e-06");
  EXPECT_EQ(format_param(ParamValue(100000.0)), "100000");
  EXPECT_EQ(format_param(ParamValue(0.0001)), "0.0001");
  EXPECT_EQ(format_param(ParamValue(-2.5e16)), "-2.5e+16");
  EXPECT_EQ(format_param(ParamValue(std::vector<double>{0.1, 0.2, 300})), "[0.1, 0.2, 300]");
  for (double v : {0.1, 1.0 / 3.0, 0.95, 1e-300, 123456789.125})
    EXPECT_EQ(std::stod(format_real(v)), v) << format_real(v);
  EXPECT_EQ(parse_param(ParamSpec::real("v", 0), format_real(0.1 + 0.2), "v"),
            ParamValue(0.1 + 0.2));
}

TEST(GraphParam, ParseFromCommandLineText) {
  EXPECT_EQ(parse_param(ParamSpec::real("v", 0), "0.95", "v"), ParamValue(0.95));
  EXPECT_EQ(parse_param(ParamSpec::integer("n", 0), "12", "n"), ParamValue(std::int64_t{12}));
  EXPECT_EQ(parse_param(ParamSpec::boolean("b", false), "yes", "b"), ParamValue(true));
  EXPECT_EQ(parse_param(ParamSpec::reals("d", {}), "1,2.5", "d"),
            ParamValue(std::vector<double>{1, 2.5}));
  EXPECT_EQ(parse_param(ParamSpec::choice("s", {"markers", "dense"}, "markers"), "dense", "s"),
            ParamValue(std::string("dense")));
  EXPECT_THROW(parse_param(ParamSpec::integer("n", 0), "1.5", "n"), EditError);
  EXPECT_THROW(parse_param(ParamSpec::real("v", 0), "abc", "v"), EditError);
  EXPECT_THROW(parse_param(ParamSpec::choice("s", {"a"}, "a"), "b", "s"), EditError);
}

}  // namespace
}  // namespace fg::graph

namespace fg::graph::testing_custom {

// A face-like payload: how nodes/ will register Mesh, Rig, ... on wires.
struct Points {
  std::vector<double> xyz;
};

}  // namespace fg::graph::testing_custom

template <>
struct fg::graph::ValueTraits<fg::graph::testing_custom::Points> {
  static constexpr std::string_view name = "Points";
  static inline int hashed = 0;  // how many times a Points payload was hashed
  static void hash(Hasher& h, const testing_custom::Points& p) {
    ++hashed;
    h.array(p.xyz);
  }
  static std::size_t byte_size(const testing_custom::Points& p) {
    return p.xyz.capacity() * sizeof(double);
  }
};

#include "graph/registry.hpp"

namespace fg::graph {
namespace {

TEST(GraphValue, CustomTypesRegisterByName) {
  using testing_custom::Points;
  Registry registry;
  EXPECT_FALSE(registry.has_port_type("Points"));
  registry.register_type<Points>("xyz triples");
  EXPECT_TRUE(registry.has_port_type("Points"));
  EXPECT_THROW(registry.register_type<Points>(), RegistryError);
  const ValuePtr v = make_value(Points{{1, 2, 3}});
  ASSERT_NE(value_if<Points>(*v), nullptr);
  EXPECT_EQ(value_if<Points>(*v)->xyz.size(), 3u);
  EXPECT_EQ(v->hash(), make_value(Points{{1, 2, 3}})->hash());
  EXPECT_NE(v->hash(), make_value(std::vector<double>{1, 2, 3})->hash());
}

// A payload shared out of a wire value is hashed by that value's hash, which is computed once:
// the same as hashing the payload itself, and following its content.
TEST(GraphValue, SharedPayloadsHashByTheirWireValue) {
  using testing_custom::Points;
  using Traits = ValueTraits<Points>;
  ValuePtr wire = make_value(Points{{1, 2, 3}});
  const Hash128 wire_hash = wire->hash();
  const std::weak_ptr<const Value> watch = wire;
  std::shared_ptr<const Points> shared = shared_payload<Points>(wire);
  ASSERT_NE(shared, nullptr);
  EXPECT_EQ(shared.get(), value_if<Points>(*wire));
  EXPECT_EQ(shared_payload<double>(wire), nullptr);

  const int hashed = Traits::hashed;
  std::shared_ptr<const Points> copy = shared;
  EXPECT_EQ(payload_hash(shared), wire_hash);
  EXPECT_EQ(payload_hash(copy), wire_hash);
  EXPECT_EQ(payload_hash(std::shared_ptr<const Points>(copy, copy.get())), wire_hash);
  EXPECT_EQ(Traits::hashed, hashed);  // not hashed again
  EXPECT_EQ(payload_hash(std::make_shared<const Points>(Points{{1, 2, 3}})), wire_hash);
  EXPECT_EQ(Traits::hashed, hashed + 1);  // not a wire value's: hashed here
  EXPECT_NE(payload_hash(shared_payload<Points>(make_value(Points{{1, 2, 4}}))), wire_hash);
  // A pointer to a part of the payload hashes as that part.
  std::shared_ptr<const std::vector<double>> part(shared, &shared->xyz);
  EXPECT_EQ(payload_hash(part), make_value(std::vector<double>{1, 2, 3})->hash());

  // The payload keeps its wire value alive, and lets it go with its last pointer.
  wire.reset();
  shared.reset();
  copy.reset();
  EXPECT_FALSE(watch.expired());
  EXPECT_EQ(part->at(2), 3.0);
  part.reset();
  EXPECT_TRUE(watch.expired());
}

TEST(GraphRegistry, InvalidDeclarationsAreRefusedByName) {
  class BadType : public Node {
   public:
    BadType() { add_input("in", "Mesh"); }
    void compute(ComputeContext&) const override {}
  };
  class BadDefault : public Node {
   public:
    BadDefault() { add_param(ParamSpec::real("x", 5).range(0, 1)); }
    void compute(ComputeContext&) const override {}
  };
  Registry registry;
  try {
    registry.register_node<BadType>({"Bad", "Test", 1, ""});
    FAIL();
  } catch (const RegistryError& e) {
    EXPECT_STREQ(e.what(), "node type 'Bad': input 'in' has unregistered type 'Mesh'");
  }
  try {
    registry.register_node<BadDefault>({"Bad2", "Test", 1, ""});
    FAIL();
  } catch (const RegistryError& e) {
    EXPECT_STREQ(e.what(), "node type 'Bad2': parameter 'x': default: 5 is outside [0, 1]");
  }
  EXPECT_EQ(registry.find("Bad"), nullptr);
  EXPECT_NE(registry.find("Input"), nullptr);
}

}  // namespace
}  // namespace fg::graph
