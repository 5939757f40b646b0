#include "gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "rpc.h"

namespace pendular::client::gnuplot {

std::string terminal_for(const std::string& out, int width, int height) {
  const auto ext = std::filesystem::path(out).extension().string();
  const std::string size = " size " + std::to_string(width) + "," + std::to_string(height);
  if (ext == ".png") return "pngcairo" + size + " enhanced font 'sans,10'";
  if (ext == ".svg") return "svg" + size + " enhanced font 'sans,10'";
  throw CliError(kUsage, "--out must end in .png or .svg, got '" + out + "'");
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string header(const std::string& out, int width, int height) {
  return "set terminal " + terminal_for(out, width, height) + "\nset output " +
         quote(std::filesystem::absolute(out).string()) + "\n";
}

void run(const std::string& script, const std::string& dir) {
  const std::string path = dir + "/plot.gp";
  std::ofstream(path) << script;
  const std::string log = dir + "/gnuplot.log";
  const pid_t pid = ::fork();
  if (pid < 0) throw CliError(kFailure, "cannot start gnuplot (fork failed)");
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    const int logfd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(devnull, 1);
    ::dup2(logfd, 2);  // gnuplot's warnings (e.g. a flat range) are not the user's business
    ::execlp("gnuplot", "gnuplot", path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 127)
    throw CliError(kFailure, "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)");
  if (WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::string first;
    std::getline(in, first);
    throw CliError(kFailure, "gnuplot failed: " + first);
  }
}

TempDir::TempDir() {
  char tmpl[] = "/tmp/pendular-plot-XXXXXX";
  if (!::mkdtemp(tmpl)) throw CliError(kFailure, "cannot create a temporary directory");
  path = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

}  // namespace pendular::client::gnuplot
