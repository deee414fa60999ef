// libFuzzer target: json_io::Parse and Dump on arbitrary text.

#include "cr3bp/json_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lt3b::fuzz::ParseOrReject(data, size, [](const std::string& text) {
    const lt3b::json_io::Json j = lt3b::json_io::Parse(text, "fuzz.json");
    lt3b::json_io::Dump(j);
  });
  return 0;
}
