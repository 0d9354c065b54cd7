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
}  // namespace

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

bool RunGnuplot(const std::string& directory, const std::string& name, const std::string& script) {
  const std::string script_path = directory + "/" + name + ".gp";
  WriteFileAtomically(script_path, script);
  if (!GnuplotAvailable()) return false;
  const std::string command = "cd " + ShellQuote(directory) + " && gnuplot " + ShellQuote(name + ".gp") +
                              " > " + ShellQuote(name + ".gnuplot.log") + " 2>&1";
  if (std::system(command.c_str()) != 0) {
    throw RuntimeFailure(script_path + ": gnuplot failed (see " + directory + "/" + name + ".gnuplot.log)");
  }
  std::remove((directory + "/" + name + ".gnuplot.log").c_str());
  return true;
}

}  // namespace gf
