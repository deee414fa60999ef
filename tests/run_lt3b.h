#ifndef LT3B_TESTS_RUN_LT3B_H_
#define LT3B_TESTS_RUN_LT3B_H_

// The built lt3b executable run as a user runs it, for the command-line tests: its exit code and
// what it wrote on stderr (stdout discarded).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace lt3b::testing {

struct Lt3bRun {
  int exit_code = -1;
  std::string stderr_text;
};

inline Lt3bRun RunLt3b(const std::string& arguments) {
  // One file per test: ctest -j runs the tests side by side.
  const std::string err = ::testing::TempDir() + "lt3b_stderr_" +
                          ::testing::UnitTest::GetInstance()->current_test_suite()->name() + "_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                          ".txt";
  const std::string command =
      std::string(LT3B_BINARY_DIR) + "/app/lt3b " + arguments + " > /dev/null 2> " + err;
  const int status = std::system(command.c_str());
  Lt3bRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  run.stderr_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return run;
}

}  // namespace lt3b::testing

#endif  // LT3B_TESTS_RUN_LT3B_H_
