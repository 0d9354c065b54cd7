// Helpers shared by the tests: scratch folders and small files.
#pragma once

#include <string>

namespace gf::test {

// A fresh, empty folder for one test, under $GF_TEST_TMP (set by ctest) or
// the system temp folder. Named after the running test.
std::string ScratchDir();

// Writes `text` to `directory`/`name` and returns the full path.
std::string WriteFile(const std::string& directory, const std::string& name, const std::string& text);

// Reads a whole file (for checking what a command wrote).
std::string ReadFile(const std::string& path);

}  // namespace gf::test
