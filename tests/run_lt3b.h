#ifndef LT3B_TESTS_RUN_LT3B_H_
#define LT3B_TESTS_RUN_LT3B_H_

// The lt3b executable this build made (LT3B_EXE, tests/CMakeLists.txt), run as a user runs it,
// for the command-line tests: its exit code and what it wrote on stdout and stderr.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

namespace lt3b::testing {

// The whole file, or "" if it cannot be read.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Lt3bRun {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

inline Lt3bRun RunLt3b(const std::string& arguments) {
  // Named after the test: ctest -j runs the tests of one executable side by side.
  const std::string base = ::testing::TempDir() + "lt3b_run_" +
                           ::testing::UnitTest::GetInstance()->current_test_suite()->name() + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = base + "_stdout.txt";
  const std::string err = base + "_stderr.txt";
  const std::string command = std::string(LT3B_EXE) + " " + arguments + " > " + out + " 2> " + err;
  const int status = std::system(command.c_str());
  Lt3bRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.stdout_text = ReadText(out);
  run.stderr_text = ReadText(err);
  return run;
}

// Bad input: exit 2 and the one line "lt3b: error: <message>" on stderr. Given out, the command
// line gets "--out <out>" and nothing may be written there.
inline void ExpectBadInput(const std::string& arguments,
                           const std::string& message,
                           const std::optional<std::string>& out = std::nullopt) {
  if (out) std::filesystem::remove_all(*out);
  const Lt3bRun run = RunLt3b(out ? arguments + " --out " + *out : arguments);
  EXPECT_EQ(run.exit_code, 2) << arguments;
  EXPECT_EQ(run.stderr_text, "lt3b: error: " + message + "\n") << arguments;
  if (out) {
    EXPECT_FALSE(std::filesystem::exists(*out)) << arguments;
  }
}

}  // namespace lt3b::testing

#endif  // LT3B_TESTS_RUN_LT3B_H_
