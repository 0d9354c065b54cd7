// Internal: the one printf-style formatter of guidefield's messages, labels
// and titles (after Ceres's internal/stringprintf.h). The result is as long
// as the text needs: no fixed buffer cuts a long message or a long path, and
// the compiler checks the arguments against the format.
#pragma once

#include <string>

namespace gf {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
std::string StringPrintf(const char* format, ...);

}  // namespace gf
