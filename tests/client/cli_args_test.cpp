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
  for (std::string sub : {"info", "health"}) {
    auto r = cli({sub, "--help"});
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << ": " << r.out;
    EXPECT_TRUE(r.err.empty()) << sub;
  }
  auto top = cli({"--help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("info"), std::string::npos);
  EXPECT_NE(top.out.find("health"), std::string::npos);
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
