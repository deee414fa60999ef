#ifndef LT3B_CR3BP_BUILTIN_CASES_H_
#define LT3B_CR3BP_BUILTIN_CASES_H_

// The built-in cases are the files cases/*.toml, embedded as text when the library is built
// (cr3bp/CMakeLists.txt generates builtin_cases.cc from builtin_cases.cc.in), so that the data of
// a case lives in one place and a built-in case is read by the same parser as any case file.

#include <span>
#include <string_view>

namespace lt3b::cr3bp {

struct BuiltinCaseText {
  std::string_view name;  // "10N": cases/10N.toml
  std::string_view toml;
};
std::span<const BuiltinCaseText> BuiltinCaseTexts();

}  // namespace lt3b::cr3bp

#endif  // LT3B_CR3BP_BUILTIN_CASES_H_
