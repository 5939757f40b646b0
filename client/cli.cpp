#include "cli.h"

#include <CLI/CLI.hpp>
#include <functional>

#include "commands_bridge.h"
#include "commands_info.h"
#include "commands_jobs.h"
#include "commands_reproduce.h"
#include "commands_store.h"
#include "commands_table.h"
#include "context.h"

namespace pendular::client {

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Context ctx;
  ctx.out = &out;
  ctx.err = &err;
  std::function<int()> action;

  CLI::App app{"pendular: the Pendular command line. Talks to a pendulard daemon over gRPC."};
  app.require_subcommand(1);
  app.add_option("--server", ctx.server, "Daemon address host:port")
      ->envname("PENDULAR_SERVER")
      ->default_val("127.0.0.1:50051");
  app.add_option("-o,--output", ctx.format_name, "Output format")
      ->check(CLI::IsMember({"table", "json", "csv"}))
      ->capture_default_str();
  app.add_option("--timeout", ctx.timeout_s, "Seconds to wait for the daemon's answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--tls-ca", ctx.security.tls_ca, "CA certificate (PEM) to verify a TLS pendulard with")
      ->envname("PENDULAR_TLS_CA");
  app.add_option("--tls-cert", ctx.security.tls_cert, "Client certificate (PEM), for a pendulard with --tls-client-ca")
      ->envname("PENDULAR_TLS_CERT");
  app.add_option("--tls-key", ctx.security.tls_key, "Private key of --tls-cert (PEM)")->envname("PENDULAR_TLS_KEY");
  app.add_option("--token", ctx.security.token, "Bearer token for a pendulard with --tokens (needs --tls-ca)")
      ->envname("PENDULAR_TOKEN");
  add_info_commands(app, ctx, action);
  add_bridge_commands(app, ctx, action);
  add_table_commands(app, ctx, action);
  add_job_commands(app, ctx, action);
  add_reproduce_command(app, ctx, action);
  add_store_commands(app, ctx, action);

  // CLI11 parses argv-style arrays; it wants them reversed.
  std::vector<std::string> rev(args.rbegin(), args.rend());
  try {
    app.parse(rev);
  } catch (const CLI::CallForHelp&) {
    // help() delegates to the deepest subcommand given, so `bridge solve --help` shows solve's.
    out << app.help();
    return kOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kOk;
  } catch (const CLI::ParseError& e) {
    err << "pendular: " << e.what() << " (see pendular --help)\n";
    return kUsage;
  }
  if (!action) {
    err << "pendular: no command given (see pendular --help)\n";
    return kUsage;
  }
  try {
    return action();
  } catch (const CliError& e) {
    err << "pendular: " << e.what() << "\n";
    return e.code();
  } catch (const std::invalid_argument& e) {
    err << "pendular: " << e.what() << "\n";
    return kUsage;
  } catch (const std::exception& e) {
    err << "pendular: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace pendular::client
