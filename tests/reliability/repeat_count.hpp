// Test support: repeat counts the sanitizer stage can lower.
#pragma once

#include <cstdlib>

namespace fg::testing {

// The environment variable `name` when it holds a positive number (the sanitizer stage lowers the
// counts, as ASan makes every run several times slower), else `fallback`.
inline int repeat_count(const char* name, int fallback) {
  const char* text = std::getenv(name);
  const int n = text ? std::atoi(text) : 0;
  return n > 0 ? n : fallback;
}

}  // namespace fg::testing
