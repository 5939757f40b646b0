#include "commands_info.h"

#include "grpc/health/v1/health.grpc.pb.h"
#include "pendular/v1/server.grpc.pb.h"

namespace pendular::client {

void add_info_commands(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* info = app.add_subcommand("info", "Show the daemon's version, git revision, uptime, data directory and workers");
  info->callback([&] {
    action = [&] {
      auto conn = ctx.connection();
      auto stub = pendular::v1::ServerService::NewStub(conn.channel);
      pendular::v1::ServerInfoResponse resp;
      auto c = conn.context();
      check(stub->ServerInfo(c.get(), {}, &resp), conn);
      print_message(resp, ctx.format(), *ctx.out);
      return int{kOk};
    };
  });

  auto* health = app.add_subcommand("health", "Ask the daemon's standard grpc.health.v1 service; exit 0 when SERVING");
  static std::string service;
  health->add_option("--service", service, "Service name to check (empty: the whole server)");
  health->callback([&] {
    action = [&] {
      auto conn = ctx.connection();
      auto stub = grpc::health::v1::Health::NewStub(conn.channel);
      grpc::health::v1::HealthCheckRequest req;
      req.set_service(service);
      grpc::health::v1::HealthCheckResponse resp;
      auto c = conn.context();
      check(stub->Check(c.get(), req, &resp), conn);
      print_message(resp, ctx.format(), *ctx.out);
      return resp.status() == grpc::health::v1::HealthCheckResponse::SERVING ? int{kOk} : int{kFailure};
    };
  });
}

}  // namespace pendular::client
