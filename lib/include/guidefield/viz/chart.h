// guidefield — charts drawn by gnuplot from a CSV that is kept beside them,
// so users can re-plot. guidefield writes the CSV and the .gp script; the
// pictures need gnuplot on the PATH (Debian: gnuplot-nox).
#pragma once

#include <string>

namespace gf {

// True if `gnuplot` can be run.
bool GnuplotAvailable();

// Writes `script` to `directory`/`name`.gp and runs gnuplot on it from
// `directory` (so the script refers to files by bare name). Returns false,
// leaving the script for later, if gnuplot is missing; throws RuntimeFailure
// "<script>: gnuplot failed: <gnuplot's last line>" if gnuplot fails. Either
// way no log is left behind.
bool RunGnuplot(const std::string& directory, const std::string& name, const std::string& script);

}  // namespace gf
