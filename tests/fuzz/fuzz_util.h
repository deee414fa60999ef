#ifndef LT3B_TESTS_FUZZ_FUZZ_UTIL_H_
#define LT3B_TESTS_FUZZ_FUZZ_UTIL_H_

// What every parser fuzz target asserts: bad input is an InputError, nothing else escapes (an
// uncaught exception aborts, and libFuzzer reports the abort as a crash).

#include <cstddef>
#include <cstdint>
#include <string>

#include "cr3bp/input_error.h"

namespace lt3b::fuzz {

template <typename Parse>
void ParseOrReject(const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const InputError&) {
  }
}

}  // namespace lt3b::fuzz

#endif  // LT3B_TESTS_FUZZ_FUZZ_UTIL_H_
