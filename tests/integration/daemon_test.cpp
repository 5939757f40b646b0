// pendulard end to end: info and health through the CLI and the C++ stubs,
// graceful stop on SIGTERM/SIGINT, the lock, and bad flags.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>

#include "grpc/health/v1/health.grpc.pb.h"
#include "pendular/v1/server.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::pendulard_path;
using pendular::testing::run;

TEST(Daemon, InfoThroughCliPrintsJsonWithVersionAndUptime) {
  Daemon d;
  auto r = run({pendular_path(), "--server", d.address(), "-o", "json", "info"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  pendular::v1::ServerInfoResponse info;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &info).ok()) << r.out;
  EXPECT_FALSE(info.version().empty());
  EXPECT_GE(info.uptime_s(), 0.0);
  EXPECT_EQ(std::filesystem::path(info.data_dir()), std::filesystem::canonical(d.data_dir()));
  EXPECT_EQ(info.listen(), d.address());
  EXPECT_GE(info.workers(), 1);
  EXPECT_EQ(info.pid(), d.pid());
}

TEST(Daemon, ServerEnvironmentVariableIsTheDefault) {
  Daemon d;
  auto r = run({pendular_path(), "-o", "json", "info"}, {"PENDULAR_SERVER=" + d.address()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(Daemon, HealthThroughCliAndStubIsServing) {
  Daemon d({"--workers", "3"});
  auto r = run({pendular_path(), "--server", d.address(), "health"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("SERVING"), std::string::npos) << r.out;

  auto channel = grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest req;
  grpc::health::v1::HealthCheckResponse resp;
  ASSERT_TRUE(health->Check(&ctx, req, &resp).ok());
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  auto server = pendular::v1::ServerService::NewStub(channel);
  grpc::ClientContext ctx2;
  pendular::v1::ServerInfoResponse info;
  ASSERT_TRUE(server->ServerInfo(&ctx2, {}, &info).ok());
  EXPECT_EQ(info.workers(), 3);
}

TEST(Daemon, SigtermStopsWithinFiveSecondsCleanlyAndFreesTheLock) {
  Daemon d;
  const std::string dir = d.data_dir();
  ASSERT_TRUE(std::filesystem::exists(dir + "/pendulard.lock"));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(d.stop(SIGTERM, 5.0), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/pendulard.lock"));
  EXPECT_NE(d.stderr_text().find("stopped cleanly"), std::string::npos) << d.stderr_text();
  EXPECT_NE(std::filesystem::file_size(dir + "/pendulard.log"), 0u);
}

TEST(Daemon, SigintAlsoStopsCleanly) {
  Daemon d;
  EXPECT_EQ(d.stop(SIGINT, 5.0), 0);
  EXPECT_NE(d.stderr_text().find("stopped cleanly"), std::string::npos);
}

TEST(Daemon, SecondDaemonOnSameDataDirIsRefused) {
  Daemon first;
  auto r = run({pendulard_path(), "--listen", "127.0.0.1:0", "--data-dir", first.data_dir()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("another pendulard"), std::string::npos) << r.err;
  // The first one is unharmed.
  auto info = run({pendular_path(), "--server", first.address(), "info"});
  EXPECT_EQ(info.exit_code, 0);
}

TEST(Daemon, RestartAfterKillNineFindsNoStaleLock) {
  char tmpl[] = "/tmp/pendular-restart-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  {
    Daemon d({}, dir);
    EXPECT_EQ(d.stop(SIGKILL, 5.0), -SIGKILL);
  }
  {
    Daemon again({}, dir);  // would throw if the lock were still held
    auto r = run({pendular_path(), "--server", again.address(), "health"});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(again.stop(SIGTERM, 5.0), 0);
    EXPECT_NE(again.stderr_text().find("did not stop cleanly"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(Daemon, BadFlagsExitTwoWithOneLine) {
  for (std::vector<std::string> args : {std::vector<std::string>{"--workers", "0"},
                                        {"--listen", "nonsense"},
                                        {"--log-level", "loud"},
                                        {"--no-such-flag"}}) {
    std::vector<std::string> argv = {pendulard_path(), "--data-dir", "/tmp/pendular-badflags"};
    argv.insert(argv.end(), args.begin(), args.end());
    auto r = run(argv);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args[0];
  }
  std::filesystem::remove_all("/tmp/pendular-badflags");
}

TEST(Daemon, ListenOnBusyPortFailsClearly) {
  Daemon first;
  char tmpl[] = "/tmp/pendular-busy-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  auto r = run({pendulard_path(), "--listen", first.address(), "--data-dir", tmpl});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot listen"), std::string::npos) << r.err;
  std::filesystem::remove_all(tmpl);
}

}  // namespace
