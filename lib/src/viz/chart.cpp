#include "guidefield/viz/chart.h"

#include <cstdio>
#include <cstdlib>

#include "guidefield/core/error.h"
#include "internal/files.h"

namespace gf {
namespace {
// Single-quoted for /bin/sh.
std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
// The last line of `text` that is not blank, without its line break.
std::string LastLine(const std::string& text) {
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return {};
  const std::size_t newline = text.rfind('\n', end);
  const std::size_t begin = newline == std::string::npos ? 0 : newline + 1;
  return text.substr(begin, end + 1 - begin);
}
}  // namespace

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

bool RunGnuplot(const std::string& directory, const std::string& name, const std::string& script) {
  const std::string script_path = directory + "/" + name + ".gp";
  WriteFileAtomically(script_path, script);
  if (!GnuplotAvailable()) return false;
  const std::string command = "cd " + ShellQuote(directory) + " && gnuplot " + ShellQuote(name + ".gp") +
                              " > " + ShellQuote(name + ".gnuplot.log") + " 2>&1";
  const std::string log_path = directory + "/" + name + ".gnuplot.log";
  const int status = std::system(command.c_str());
  std::string log;
  try {
    log = ReadTextFile(log_path);
  } catch (const InputError&) {
  }
  std::remove(log_path.c_str());
  if (status != 0) {
    // The message carries gnuplot's complaint: a failed command leaves no
    // files behind (StagedFolder), the log included.
    const std::string last_line = LastLine(log);
    throw RuntimeFailure(script_path + ": gnuplot failed" + (last_line.empty() ? std::string() : ": " + last_line));
  }
  return true;
}

}  // namespace gf
