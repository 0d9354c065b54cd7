// Running the guidefield tool from a test as a user would: through the shell,
// with stdout and stderr captured in files. Shared by the app tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace gf {

struct Result {
  int code = -1;    // exit status (−1 if it did not exit normally)
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs `guidefield ARGS` (ARGS already quoted as needed), capturing its output
// in files under `dir`. `prefix` goes before the command: environment
// settings ("PATH=/x:$PATH"), or "timeout 120" so that a hang fails a test
// (exit 124) instead of stopping the suite.
inline Result RunCli(const std::string& dir, const std::string& args, const std::string& prefix = "") {
  static int counter = 0;
  const std::string stem = dir + "/run" + std::to_string(counter++);
  const std::string command = prefix + (prefix.empty() ? "" : " ") + Quote(GF_CLI_PATH) + " " + args + " >" +
                              Quote(stem + ".out") + " 2>" + Quote(stem + ".err") + " </dev/null";
  const int status = std::system(command.c_str());
  Result result;
  result.code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  result.out = test::ReadFile(stem + ".out");
  result.err = test::ReadFile(stem + ".err");
  std::filesystem::remove(stem + ".out");
  std::filesystem::remove(stem + ".err");
  return result;
}

inline bool IsOneLine(const std::string& text) {
  return !text.empty() && text.back() == '\n' && text.find('\n') == text.size() - 1;
}

// A failure as the tool promises it: non-zero exit, one line on stderr,
// nothing on stdout.
#define EXPECT_CLEAN_FAILURE(result)                                   \
  do {                                                                 \
    const Result& r_ = (result);                                       \
    EXPECT_NE(r_.code, 0);                                             \
    EXPECT_TRUE(IsOneLine(r_.err)) << "stderr: [" << r_.err << "]";    \
    EXPECT_EQ(r_.out, "") << "stdout: [" << r_.out << "]";             \
  } while (0)

}  // namespace gf
