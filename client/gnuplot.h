// Running gnuplot (Debian's gnuplot-nox) on a generated script: the CLI writes data and a script to
// a temporary directory, gnuplot draws the file. Shared by every `pendular plot` figure.
#pragma once

#include <string>

namespace pendular::client::gnuplot {

// "set terminal ..." argument for the output's extension (.png or .svg); width x height in pixels.
// Throws CliError(kUsage) naming --out for any other extension.
std::string terminal_for(const std::string& out, int width = 1200, int height = 500);
// A gnuplot single-quoted string literal.
std::string quote(const std::string& s);
// "set terminal ...\nset output '<absolute out>'\n".
std::string header(const std::string& out, int width = 1200, int height = 500);
// Writes `script` to dir/plot.gp and runs gnuplot on it; its stderr goes to dir/gnuplot.log.
// Throws CliError(kFailure) if gnuplot is missing or fails (with gnuplot's first line).
void run(const std::string& script, const std::string& dir);

// A fresh directory under /tmp, removed with everything in it when this goes out of scope.
struct TempDir {
  std::string path;
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace pendular::client::gnuplot
