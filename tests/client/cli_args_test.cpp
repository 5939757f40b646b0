// CLI argument errors: exit code 2 and one line naming what was wrong;
// --help on every subcommand; an unreachable daemon exits 3 with one line.
#include <gtest/gtest.h>

#include <sstream>

#include "cli.h"

namespace {

struct Outcome {
  int code;
  std::string out, err;
};

Outcome cli(std::vector<std::string> args) {
  std::ostringstream out, err;
  int code = pendular::client::run_cli(args, out, err);
  return {code, out.str(), err.str()};
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(CliArgs, NoCommandIsUsageError) {
  auto r = cli({});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

TEST(CliArgs, UnknownCommandIsUsageError) {
  auto r = cli({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

TEST(CliArgs, BadOutputFormatNamesTheChoices) {
  auto r = cli({"-o", "xml", "info"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("table"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("json"), std::string::npos) << r.err;
}

TEST(CliArgs, NonPositiveTimeoutIsUsageError) {
  auto r = cli({"--timeout", "-3", "info"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

TEST(CliArgs, UnknownFlagIsUsageError) {
  auto r = cli({"info", "--bogus"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
}

TEST(CliArgs, HelpWorksOnEverySubcommand) {
  const std::vector<std::vector<std::string>> commands = {
      {"info"}, {"health"}, {"bridge"}, {"bridge", "solve"}, {"bridge", "at"}, {"bridge", "rupture"},
      {"bridge", "sweep"}, {"bridge", "compare"}, {"table"}, {"table", "build"}, {"table", "list"},
      {"table", "query"}, {"table", "export"}, {"submit"}, {"submit", "triaxial"}, {"submit", "isotropic"},
      {"submit", "swcc"}, {"submit", "campaign"}, {"jobs"}, {"status"}, {"watch"}, {"cancel"}, {"results"},
      {"summary"}, {"plot"}};
  for (auto args : commands) {
    const std::string name = args.back();
    args.push_back("--help");
    auto r = cli(args);
    EXPECT_EQ(r.code, 0) << name;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << name << ": " << r.out;
    // The help is the subcommand's own, not the top level's.
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
    EXPECT_TRUE(r.err.empty()) << name;
  }
  auto top = cli({"--help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("info"), std::string::npos);
  EXPECT_NE(top.out.find("health"), std::string::npos);
}

TEST(CliArgs, MissingRequiredFlagsAreUsageErrors) {
  for (std::vector<std::string> args : {std::vector<std::string>{"bridge", "solve", "--r", "2", "--theta", "20"},
                                        {"table", "query", "abc"},
                                        {"status"},
                                        {"plot", "j-1"},
                                        {"bridge", "at", "--r", "2", "--theta", "20", "--ustar", "1"}}) {
    auto r = cli(args);
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
}

TEST(CliArgs, UnitErrorsAreUsageErrorsBeforeAnyCall) {
  // Port 1: had the CLI called the daemon it would exit 3, so 2 proves it checked first.
  for (std::vector<std::string> args :
       {std::vector<std::string>{"bridge", "at", "--r1", "1 furlong", "--r2", "1mm", "--suction", "1kPa", "--theta", "0",
                                 "--distance", "0um"},
        {"table", "build", "--theta", "20", "--rmin", "1mm", "--rmax", "2mm", "--suction", "20 psi"},
        {"submit", "campaign", "--confining", "ten kPa"}}) {
    std::vector<std::string> full = {"--server", "127.0.0.1:1"};
    full.insert(full.end(), args.begin(), args.end());
    auto r = cli(full);
    EXPECT_EQ(r.code, 2) << args[0] << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
}

TEST(CliArgs, UnreachableServerExitsThreeWithOneLine) {
  // Port 1 on loopback: nothing listens there in a test sandbox.
  auto r = cli({"--server", "127.0.0.1:1", "--timeout", "5", "info"});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("pendulard"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
