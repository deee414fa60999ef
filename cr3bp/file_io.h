#ifndef LT3B_CR3BP_FILE_IO_H_
#define LT3B_CR3BP_FILE_IO_H_

#include <cstddef>
#include <string>

namespace lt3b {

// Writes content to a temporary file beside path and renames it over path, so that a reader sees
// the old file or the whole new one, never a part. Throws InputError naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The largest input file ReadFile accepts; lt3b's case and solution files are kilobytes.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

// The whole file; throws InputError naming the path when it cannot be read (missing, a
// directory, larger than kMaxInputBytes).
std::string ReadFile(const std::string& path);

}  // namespace lt3b

#endif  // LT3B_CR3BP_FILE_IO_H_
