// libFuzzer target: shooting::IndirectSolutionFromJson on arbitrary text read as a 10 N file.

#include "cr3bp/json_io.h"
#include "shooting/solution_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lt3b::cr3bp::Case c = lt3b::cr3bp::BuiltinCase("10N");
  lt3b::fuzz::ParseOrReject(data, size, [](const std::string& text) {
    lt3b::shooting::IndirectSolutionFromJson(
        lt3b::json_io::Parse(text, "fuzz.json"), c, "fuzz.json");
  });
  return 0;
}
