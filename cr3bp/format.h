#ifndef LT3B_CR3BP_FORMAT_H_
#define LT3B_CR3BP_FORMAT_H_

#include <array>
#include <charconv>
#include <cstdio>
#include <string>

namespace lt3b {

// printf-style formatting into a string of whatever length the text needs: the progress lines,
// notes and reports of every stage are built this way.
template <typename... Args>
std::string Format(const char* format, Args... args) {
  const int length = std::snprintf(nullptr, 0, format, args...);
  if (length <= 0) return {};
  std::string text(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(text.data(), text.size(), format, args...);
  text.pop_back();
  return text;
}

// The shortest decimal that reads back as x: messages show exactly the value given, and files
// and reports print a published figure as it was printed.
inline std::string ShortestDecimal(double x) {
  std::array<char, 32> buffer;
  const std::to_chars_result result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace lt3b

#endif  // LT3B_CR3BP_FORMAT_H_
