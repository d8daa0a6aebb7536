#include "graph/param.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "graph/error.hpp"

namespace fg::graph {

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Bool:
      return "bool";
    case ParamKind::Int:
      return "int";
    case ParamKind::Double:
      return "double";
    case ParamKind::String:
      return "string";
    case ParamKind::Path:
      return "path";
    case ParamKind::Enum:
      return "enum";
    case ParamKind::Doubles:
      return "doubles";
  }
  return "?";
}

namespace {

ParamSpec make(std::string name, ParamKind kind, ParamValue value) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.kind = kind;
  spec.default_value = std::move(value);
  return spec;
}

}  // namespace

// The shortest digits that read back as v (std::to_chars), written out in full for magnitudes
// from 1e-4 up to 1e16 (100000, not 1e+05) and in scientific notation beyond, as Python's repr.
std::string format_real(double v) {
  char buf[400];  // a fixed double takes at most ~330 characters
  std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  if (r.ec != std::errc()) return "?";
  *r.ptr = '\0';  // the exponent is read as a C string
  const char* e = std::find(buf, r.ptr, 'e');
  const int exponent = e == r.ptr ? 0 : std::atoi(e + 1);
  if (exponent >= -4 && exponent < 16) {
    r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    if (r.ec != std::errc()) return "?";
  }
  return std::string(buf, r.ptr);
}

ParamSpec ParamSpec::boolean(std::string name, bool value) {
  return make(std::move(name), ParamKind::Bool, value);
}
ParamSpec ParamSpec::integer(std::string name, std::int64_t value) {
  return make(std::move(name), ParamKind::Int, value);
}
ParamSpec ParamSpec::real(std::string name, double value) {
  return make(std::move(name), ParamKind::Double, value);
}
ParamSpec ParamSpec::text(std::string name, std::string value) {
  return make(std::move(name), ParamKind::String, std::move(value));
}
ParamSpec ParamSpec::path(std::string name, std::string value) {
  return make(std::move(name), ParamKind::Path, std::move(value));
}
ParamSpec ParamSpec::choice(std::string name, std::vector<std::string> choices, std::string value) {
  ParamSpec spec = make(std::move(name), ParamKind::Enum, std::move(value));
  spec.choices = std::move(choices);
  return spec;
}
ParamSpec ParamSpec::reals(std::string name, std::vector<double> value) {
  return make(std::move(name), ParamKind::Doubles, std::move(value));
}
ParamSpec& ParamSpec::range(double lo, double hi) {
  min = lo;
  max = hi;
  return *this;
}
ParamSpec& ParamSpec::describe(std::string text) {
  doc = std::move(text);
  return *this;
}
ParamSpec& ParamSpec::hint(std::string text) {
  ui_hint = std::move(text);
  return *this;
}

ParamSpec& ParamSpec::writes_file() {
  output_file = true;
  return *this;
}

ParamSpec& ParamSpec::track_file() {
  stamp_file = true;
  return *this;
}

ParamValue ParamSpec::coerce(const ParamValue& value, const std::string& context) const {
  auto fail = [&](const std::string& why) -> EditError { return EditError(context + ": " + why); };
  auto check_range = [&](double v) {
    if ((min && v < *min) || (max && v > *max))
      throw fail(format_real(v) + " is outside [" + format_real(min.value_or(-INFINITY)) + ", " +
                 format_real(max.value_or(INFINITY)) + "]");
  };
  const std::string expected =
      std::string("expected ") + to_string(kind) + ", got " + format_param(value);
  switch (kind) {
    case ParamKind::Bool:
      if (!std::holds_alternative<bool>(value)) throw fail(expected);
      return value;
    case ParamKind::Int: {
      std::int64_t v;
      if (auto i = std::get_if<std::int64_t>(&value)) {
        v = *i;
      } else if (auto d = std::get_if<double>(&value);
                 d && std::trunc(*d) == *d && std::abs(*d) < 9.0e15) {
        v = static_cast<std::int64_t>(*d);
      } else {
        throw fail(expected);
      }
      check_range(static_cast<double>(v));
      return v;
    }
    case ParamKind::Double: {
      double v;
      if (auto d = std::get_if<double>(&value))
        v = *d;
      else if (auto i = std::get_if<std::int64_t>(&value))
        v = static_cast<double>(*i);
      else
        throw fail(expected);
      if (!std::isfinite(v)) throw fail("value is not finite");
      check_range(v);
      return v;
    }
    case ParamKind::String:
    case ParamKind::Path:
      if (!std::holds_alternative<std::string>(value)) throw fail(expected);
      return value;
    case ParamKind::Enum: {
      auto s = std::get_if<std::string>(&value);
      if (!s) throw fail(expected);
      for (const auto& c : choices)
        if (c == *s) return value;
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      throw fail("\"" + *s + "\" is not one of: " + list);
    }
    case ParamKind::Doubles: {
      auto v = std::get_if<std::vector<double>>(&value);
      if (!v) throw fail(expected);
      for (double x : *v) check_range(x);
      return value;
    }
  }
  throw fail(expected);
}

ParamValue parse_param(const ParamSpec& spec, const std::string& text, const std::string& context) {
  auto number = [&](const std::string& item) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw EditError(context + ": '" + item + "' is not a number");
    return v;
  };
  ParamValue value;
  switch (spec.kind) {
    case ParamKind::Bool:
      if (text == "true" || text == "1" || text == "yes" || text == "on")
        value = true;
      else if (text == "false" || text == "0" || text == "no" || text == "off")
        value = false;
      else
        throw EditError(context + ": '" + text + "' is not true or false");
      break;
    case ParamKind::Int:
    case ParamKind::Double:
      value = number(text);
      break;
    case ParamKind::String:
    case ParamKind::Path:
    case ParamKind::Enum:
      value = text;
      break;
    case ParamKind::Doubles: {
      std::vector<double> list;
      std::stringstream in(text);
      for (std::string item; std::getline(in, item, ',');) list.push_back(number(item));
      value = std::move(list);
      break;
    }
  }
  return spec.coerce(value, context);
}

void hash_param(Hasher& h, const ParamValue& value) {
  h.u64(value.index());
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>)
          h.boolean(v);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          h.i64(v);
        else if constexpr (std::is_same_v<T, double>)
          h.f64(v);
        else if constexpr (std::is_same_v<T, std::string>)
          h.string(v);
        else {
          h.u64(v.size());
          for (double x : v) h.f64(x);
        }
      },
      value);
}

std::string format_param(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>)
          return format_real(v);
        else if constexpr (std::is_same_v<T, std::string>)
          return "\"" + v + "\"";
        else {
          std::string out = "[";
          for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_real(v[i]);
          return out + "]";
        }
      },
      value);
}

}  // namespace fg::graph
