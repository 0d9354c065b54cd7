// Helpers shared by the tests: scratch folders and small files.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <typeinfo>
#include <utility>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"

namespace gf::test {

// A fresh, empty folder for one test, under $GF_TEST_TMP (set by ctest) or
// the system temp folder. Named after the running test.
std::string ScratchDir();

// Writes `text` to `directory`/`name` and returns the full path.
std::string WriteFile(const std::string& directory, const std::string& name, const std::string& text);

// Reads a whole file (for checking what a command wrote).
std::string ReadFile(const std::string& path);

// Runs `f`, expects an exception of type E (a gf::Error), and returns its
// message (checked to be one line starting with `prefix`).
template <typename E, typename F>
std::string ErrorMessage(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const E& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message does not start with " << prefix << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << typeid(E).name() << ", got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected " << typeid(E).name() << ", nothing was thrown";
  return "";
}

// The same for a gf::InputError.
template <typename F>
std::string InputErrorMessage(const std::string& prefix, F&& f) {
  return ErrorMessage<InputError>(prefix, std::forward<F>(f));
}

// Möller–Trumbore in double, independent of Embree: the distance along
// o + t·d (t > 0) to triangle (a, b, c), if the ray hits it.
std::optional<double> RayTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                                  const glm::dvec3& b, const glm::dvec3& c);

}  // namespace gf::test

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)
