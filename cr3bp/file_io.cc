#include "cr3bp/file_io.h"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "cr3bp/input_error.h"

namespace lt3b {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw InputError("cannot create directory for " + path + ": " + ec.message());
  }
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError("cannot write " + path + ": " + std::strerror(errno));
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw InputError("cannot write " + path + ": " + reason);
  }
}

std::string ReadFile(const std::string& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (file == nullptr) throw InputError("cannot read " + path + ": " + std::strerror(errno));
  std::string text;
  std::array<char, 1 << 16> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) {
    text.append(buffer.data(), n);
    // A device or a runaway file (/dev/zero, a log) would otherwise fill the memory.
    if (text.size() > kMaxInputBytes) {
      throw InputError("cannot read " + path + ": larger than " +
                       std::to_string(kMaxInputBytes >> 20) + " MiB, not an lt3b input file");
    }
  }
  // fread of a directory fails with EISDIR, which strerror names.
  if (std::ferror(file.get()) != 0) {
    throw InputError("cannot read " + path + ": " + std::strerror(errno));
  }
  return text;
}

}  // namespace lt3b
