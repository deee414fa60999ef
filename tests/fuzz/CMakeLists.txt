# libFuzzer targets for the parsers of lt3b's input files; only with -DLT3B_FUZZ=ON and
# clang++. Each links only the stage that holds its parser. Run one as
#   <name>_fuzz -max_total_time=600 tests/fuzz/corpus/<name>/
function(lt3b_add_fuzzer name library)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${library} lt3b_warnings)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()
lt3b_add_fuzzer(case_toml lt3b_cr3bp)
lt3b_add_fuzzer(json_parse lt3b_cr3bp)
lt3b_add_fuzzer(approx_json lt3b_approx)
lt3b_add_fuzzer(indirect_json lt3b_shooting)
