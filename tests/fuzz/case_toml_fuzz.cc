// libFuzzer target: cr3bp::ParseCaseToml on arbitrary text, and a round trip of what it accepts.

#include <cstdlib>

#include "cr3bp/case_toml.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lt3b::fuzz::ParseOrReject(data, size, [](const std::string& text) {
    const lt3b::cr3bp::Case c = lt3b::cr3bp::ParseCaseToml(text, "fuzz.toml");
    // An accepted case writes out and reads back as accepted (CaseToToml's contract).
    const lt3b::cr3bp::Case back =
        lt3b::cr3bp::ParseCaseToml(lt3b::cr3bp::CaseToToml(c), "round-trip.toml");
    if (back.name != c.name || back.mu != c.mu || back.initial != c.initial) std::abort();
  });
  return 0;
}
