// pendulard: the Pendular daemon. Parses flags, owns the data directory,
// and runs the gRPC server until SIGTERM or SIGINT.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "bridge_service.h"
#include "daemon_lock.h"
#include "experiment_service.h"
#include "job_queue.h"
#include "logging.h"
#include "server_service.h"
#include "store.h"
#include "store_service.h"
#include "store_startup.h"
#include "table_cache.h"
#include "table_service.h"
#include "version.h"

namespace {

std::string default_data_dir() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::string(xdg) + "/pendular";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.local/share/pendular";
  return "./pendular-data";
}

// host:port with a numeric port in [0, 65535]; 0 asks the kernel for a free one.
bool valid_listen(const std::string& s) {
  auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == s.size()) return false;
  const std::string port = s.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) return false;
  return std::stoi(port) <= 65535;
}

constexpr auto kShutdownGrace = std::chrono::seconds(3);

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pendulard: the Pendular daemon. Serves bridge queries, bridge tables and queued DEM "
               "experiments over gRPC, and keeps jobs and results in SQLite."};
  std::string listen = "127.0.0.1:50051";
  std::string data_dir = default_data_dir();
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string log_level = "info";
  int table_cache_mb = 1024;
  pendular::server::ExperimentLimits limits;
  pendular::server::StartupOptions startup;
  int max_attempts = 3;
  int max_watchers = 256;
  app.add_option("--listen", listen, "Address to serve on, host:port (port 0 picks a free one)")
      ->capture_default_str();
  app.add_option("--data-dir", data_dir, "Directory for the SQLite store, logs and lock")->capture_default_str();
  app.add_option("--workers", workers, "Experiment worker threads, 1 to 256")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--table-cache-mb", table_cache_mb, "Memory for built bridge tables, MiB (least recently used go first)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--max-particles", limits.max_particles, "Largest sample a job may ask for")
      ->check(CLI::Range(50, 10000000))
      ->capture_default_str();
  app.add_option("--max-queued-jobs", limits.max_queued_jobs, "Most jobs waiting in the queue")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--max-series-rows", limits.max_series_rows, "Most time-series rows a job may record")
      ->check(CLI::Range(10, 100000000))
      ->capture_default_str();
  app.add_option("--max-attempts", max_attempts,
                 "Starts a job gets: one found running after that many daemon crashes is failed, not retried")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--max-watchers", max_watchers, "Most WatchJob streams open at once (more get RESOURCE_EXHAUSTED)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  auto* init_flag = app.add_flag("--init", startup.init,
                                 "Start a new, empty store even though this data directory held one (its files are "
                                 "moved to DIR/lost-<time>/, never deleted)");
  auto* recover_flag = app.add_flag("--recover", startup.recover,
                                    "Start from a damaged or incomplete store: every row still readable (checksums "
                                    "holding) is copied into a new store; the damaged files go to DIR/lost-<time>/");
  auto* restore_flag = app.add_option("--restore", startup.restore_from,
                                      "Put a backup made by `pendular backup FILE` in place (checked first; the files "
                                      "it replaces go to DIR/replaced-<time>/), then start from it");
  app.add_flag("--integrity-check", startup.full_check,
               "Check the store with SQLite's full integrity_check at start (default: quick_check)");
  init_flag->excludes(recover_flag);
  init_flag->excludes(restore_flag);
  recover_flag->excludes(restore_flag);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.set_version_flag("--version", std::string(pendular::kVersion) + " (" + pendular::kGitRevision + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pendulard: " << e.what() << " (see pendulard --help)\n";
    return 2;
  }
  if (!valid_listen(listen)) {
    std::cerr << "pendulard: --listen must be host:port with port in [0, 65535], got '" << listen << "'\n";
    return 2;
  }

  // Block the stop signals in every thread; one thread waits for them, so the
  // shutdown runs in ordinary code rather than in a signal handler.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::error_code ec;
  std::filesystem::create_directories(data_dir, ec);
  if (ec) {
    std::cerr << "pendulard: cannot create --data-dir " << data_dir << ": " << ec.message() << "\n";
    return 2;
  }
  data_dir = std::filesystem::absolute(data_dir).lexically_normal().string();
  try {
    pendular::server::setup_logging(data_dir, log_level);
  } catch (const std::exception& e) {
    std::cerr << "pendulard: " << e.what() << "\n";
    return 2;
  }

  try {
    pendular::server::DaemonLock lock(data_dir + "/pendulard.lock");
    std::unique_ptr<pendular::server::DataDirStore> opened;
    try {
      opened = pendular::server::DataDirStore::open(data_dir, startup);
    } catch (const pendular::server::StoreRefused& e) {
      spdlog::critical("{}", e.what());
      return 1;
    }
    pendular::server::Store* store = &opened->store();
    pendular::server::StoreServiceImpl::remove_leftovers(data_dir);
    if (int crashed = store->reap_crashed_runs(); crashed > 0)
      spdlog::warn("the previous pendulard on this data directory did not stop cleanly ({} run(s))", crashed);

    pendular::server::DaemonInfo info{pendular::kVersion, pendular::kGitRevision, data_dir, listen,
                                      workers, store->schema_version(), std::chrono::steady_clock::now()};
    pendular::server::ServerServiceImpl server_service(info);
    pendular::server::BridgeServiceImpl bridge_service;
    const int build_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    pendular::server::TableCache table_cache(*store, static_cast<std::size_t>(table_cache_mb) << 20, build_threads);
    pendular::server::TableServiceImpl table_service(table_cache, *store, data_dir);
    pendular::server::JobQueue job_queue(*store, workers, &table_cache, max_attempts, data_dir);
    pendular::server::ExperimentServiceImpl experiment_service(*store, job_queue, limits, {data_dir, max_watchers});
    pendular::server::StoreServiceImpl store_service(*store, data_dir);

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    int bound_port = 0;
    // gRPC sets SO_REUSEPORT by default, which would let a second daemon
    // silently share a busy port; we want the bind to fail instead.
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.AddListeningPort(listen, grpc::InsecureServerCredentials(), &bound_port);
    builder.RegisterService(&server_service);
    builder.RegisterService(&bridge_service);
    builder.RegisterService(&table_service);
    builder.RegisterService(&experiment_service);
    builder.RegisterService(&store_service);
    std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
    if (!server || bound_port == 0) {
      spdlog::error("cannot listen on {}: address in use or not valid; pass another --listen", listen);
      return 1;
    }
    const std::string bound = listen.substr(0, listen.rfind(':') + 1) + std::to_string(bound_port);
    server_service.set_listen(bound);
    const std::int64_t run_id = store->begin_run(pendular::kVersion, bound);
    opened->mark_running(run_id);
    job_queue.start();
    server->GetHealthCheckService()->SetServingStatus(true);
    spdlog::info("pendulard {} ({}) serving on {} with {} worker(s), data in {}", pendular::kVersion,
                 pendular::kGitRevision, bound, workers, data_dir);
    // Machine-readable readiness line: tests and scripts wait for it instead of sleeping.
    std::cout << "listening on " << bound << std::endl;

    std::thread waiter([&] {
      int sig = 0;
      sigwait(&stop_signals, &sig);
      spdlog::info("received {}, shutting down (in-flight calls get {} s)", sig == SIGTERM ? "SIGTERM" : "SIGINT",
                   kShutdownGrace.count());
      server->GetHealthCheckService()->SetServingStatus(false);
      job_queue.request_stop();
      experiment_service.stop_streams();
      server->Shutdown(std::chrono::system_clock::now() + kShutdownGrace);
    });
    server->Wait();
    waiter.join();
    // Running jobs are interrupted and queued again; the next start runs them.
    job_queue.stop();
    try {
      store->end_run(run_id);
    } catch (const std::exception& e) {
      spdlog::error("the run's end could not be recorded: {}", e.what());
    }
    if (opened->close_cleanly())
      spdlog::info("pendulard stopped cleanly; store closed");
    else
      spdlog::warn("pendulard stopped; the store's WAL is kept and replayed at the next start");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
