// libFuzzer target: approx::ApproxSolutionFromJson on arbitrary text read as a 10 N approx file.

#include "approx/solution_io.h"
#include "cr3bp/json_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const lt3b::cr3bp::Case c = lt3b::cr3bp::BuiltinCase("10N");
  lt3b::fuzz::ParseOrReject(data, size, [](const std::string& text) {
    lt3b::approx::ApproxSolutionFromJson(lt3b::json_io::Parse(text, "fuzz.json"), c, "fuzz.json");
  });
  return 0;
}
