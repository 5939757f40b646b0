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
#include <fstream>
#include <sstream>
#include <thread>

#include "bridge_service.h"
#include "auth.h"
#include "daemon_lock.h"
#include "experiment_service.h"
#include "job_queue.h"
#include "logging.h"
#include "result_files_service.h"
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

// The host part of host:port ("[::1]:5" -> "[::1]").
std::string listen_host(const std::string& s) { return s.substr(0, s.rfind(':')); }

std::string read_pem(const std::string& flag, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(flag + " " + path + " cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  if (s.str().find("-----BEGIN ") == std::string::npos)
    throw std::invalid_argument(flag + " " + path + " is not a PEM file");
  return s.str();
}

// pendular-run beside this pendulard (build/bin, or the install's bin).
std::string default_runner() {
  std::error_code ec;
  auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "pendular-run";
  return (self.parent_path() / "pendular-run").string();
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
  std::string executor = "local";
  pendular::server::SlurmOptions slurm;
  slurm.runner = default_runner();
  std::string tls_cert, tls_key, tls_client_ca, tokens_path;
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
  double max_packing_mb = static_cast<double>(limits.max_packing_bytes) / (1 << 20);
  double max_vtk_mb = static_cast<double>(limits.max_vtk_bytes) / (1 << 20);
  app.add_option("--max-packing-mb", max_packing_mb,
                 "Largest packing file a spec may carry (scene.packing, pendular submit --packing), MiB")
      ->check(CLI::Range(0.001, 4096.0))
      ->capture_default_str();
  app.add_option("--max-vtk-records", limits.max_vtk_records, "Most VTK records one job may write (outputs.vtk_interval)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--max-vtk-mb", max_vtk_mb, "Most VTK bytes one job may keep in the data directory, MiB")
      ->check(CLI::Range(1.0, 16.0 * 1024 * 1024))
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
  bool no_sample_cache = false, clear_sample_cache = false;
  app.add_flag("--no-sample-cache", no_sample_cache,
               "Prepare every triaxial sample anew instead of starting from one a job of the same sample, "
               "preparation and sigma3 stored (the results are the same bits either way)");
  app.add_flag("--clear-sample-cache", clear_sample_cache,
               "Delete the prepared samples the store keeps, at start (they are prepared again when needed)");
  app.add_flag("--integrity-check", startup.full_check,
               "Check the store with SQLite's full integrity_check at start (default: quick_check)");
  init_flag->excludes(recover_flag);
  init_flag->excludes(restore_flag);
  recover_flag->excludes(restore_flag);
  app.add_option("--executor", executor,
                 "Where jobs run: local (this daemon's --workers threads) or slurm (one sbatch per job)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  app.add_option("--slurm-partition", slurm.partition, "Slurm partition for jobs (default: the cluster's default)");
  app.add_option("--slurm-cpus-per-job", slurm.cpus_per_job, "CPUs (and OpenMP threads) per Slurm job")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--slurm-time", slurm.time_limit, "Time limit per Slurm job, as sbatch --time (minutes, or D-HH:MM:SS)")
      ->capture_default_str();
  app.add_option("--slurm-work-dir", slurm.work_dir,
                 "Directory the nodes share with this daemon, for each job's spec, progress and result files "
                 "(default DATA_DIR/slurm)");
  app.add_option("--slurm-runner", slurm.runner, "pendular-run as the nodes see it")->capture_default_str();
  app.add_option("--slurm-poll-ms", slurm.poll_ms, "How often Slurm is asked for job states, ms")
      ->check(CLI::Range(100, 600000))
      ->capture_default_str();
  app.add_option("--tls-cert", tls_cert, "Server certificate (PEM): serve TLS");
  app.add_option("--tls-key", tls_key, "Private key of --tls-cert (PEM)");
  app.add_option("--tls-client-ca", tls_client_ca, "Also require client certificates signed by this CA (PEM)");
  app.add_option("--tokens", tokens_path,
                 "Bearer tokens, one 'TOKEN USER ROLE' per line (role user or admin), mode 0600: every call needs "
                 "one; users see only their own jobs");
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
  limits.max_packing_bytes = static_cast<std::int64_t>(max_packing_mb * (1 << 20));
  limits.max_vtk_bytes = static_cast<std::int64_t>(max_vtk_mb * (1 << 20));
  if (!valid_listen(listen)) {
    std::cerr << "pendulard: --listen must be host:port with port in [0, 65535], got '" << listen << "'\n";
    return 2;
  }
  // Block the stop signals in every thread; one thread waits for them, so the
  // shutdown runs in ordinary code rather than in a signal handler. Before anything
  // of gRPC starts (credentials do), so no thread of its own can take them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const bool tls = !tls_cert.empty() || !tls_key.empty();
  if (tls && (tls_cert.empty() || tls_key.empty())) {
    std::cerr << "pendulard: --tls-cert and --tls-key go together\n";
    return 2;
  }
  if (!tls_client_ca.empty() && !tls) {
    std::cerr << "pendulard: --tls-client-ca needs --tls-cert and --tls-key\n";
    return 2;
  }
  if (!tokens_path.empty() && !tls) {
    std::cerr << "pendulard: --tokens needs --tls-cert and --tls-key (a token sent in plaintext can be read on the "
                 "way)\n";
    return 2;
  }
  if (!pendular::server::is_loopback_host(listen_host(listen)) && (!tls || tokens_path.empty())) {
    std::cerr << "pendulard: --listen " << listen << " is reachable beyond this machine: add"
              << (tls ? "" : " --tls-cert FILE --tls-key FILE") << (tokens_path.empty() ? " --tokens FILE" : "")
              << " (or listen on 127.0.0.1)\n";
    return 2;
  }
  std::shared_ptr<const pendular::server::TokenTable> tokens;
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::InsecureServerCredentials();
  try {
    if (!tokens_path.empty()) tokens = pendular::server::TokenTable::load(tokens_path);
    if (tls) {
      grpc::SslServerCredentialsOptions ssl(tls_client_ca.empty()
                                                ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                                : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
      ssl.pem_key_cert_pairs.push_back({read_pem("--tls-key", tls_key), read_pem("--tls-cert", tls_cert)});
      if (!tls_client_ca.empty()) ssl.pem_root_certs = read_pem("--tls-client-ca", tls_client_ca);
      credentials = grpc::SslServerCredentials(ssl);
      if (tokens)
        credentials->SetAuthMetadataProcessor(std::make_shared<pendular::server::TokenAuthProcessor>(tokens));
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "pendulard: " << e.what() << "\n";
    return 2;
  }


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

  // Slurm is checked before the store is touched: a refusal here leaves the data directory as it was.
  if (executor == "slurm") {
    if (slurm.work_dir.empty()) slurm.work_dir = data_dir + "/slurm";
    slurm.work_dir = std::filesystem::absolute(slurm.work_dir).lexically_normal().string();
    if (const std::string why = pendular::server::SlurmExecutor::preflight(slurm); !why.empty()) {
      std::cerr << "pendulard: --executor slurm: " << why << "\n";
      return 2;
    }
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
    if (clear_sample_cache)
      spdlog::warn("--clear-sample-cache: deleted {} prepared sample(s)", store->clear_prepared_samples());

    pendular::server::DaemonInfo info{pendular::kVersion, pendular::kGitRevision, data_dir, listen,
                                      workers, store->schema_version(), std::chrono::steady_clock::now()};
    pendular::server::ServerServiceImpl server_service(info);
    pendular::server::BridgeServiceImpl bridge_service;
    const int build_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    pendular::server::TableCache table_cache(*store, static_cast<std::size_t>(table_cache_mb) << 20, build_threads);
    pendular::server::TableServiceImpl table_service(table_cache, *store, data_dir);
    pendular::server::JobQueue job_queue(*store, workers, &table_cache, max_attempts, data_dir);
    job_queue.set_vtk_limits(static_cast<std::size_t>(limits.max_vtk_records),
                             static_cast<std::uint64_t>(limits.max_vtk_bytes));
    job_queue.set_sample_cache(!no_sample_cache);
    slurm.data_dir = data_dir;
    slurm.max_vtk_records = static_cast<std::size_t>(limits.max_vtk_records);
    slurm.max_vtk_bytes = static_cast<std::uint64_t>(limits.max_vtk_bytes);
    if (executor == "slurm") job_queue.use_slurm(slurm);
    pendular::server::ExperimentServiceImpl experiment_service(*store, job_queue, limits,
                                                               {data_dir, max_watchers, tokens});
    pendular::server::StoreServiceImpl store_service(*store, data_dir, tokens);
    pendular::server::ResultFilesServiceImpl result_files_service(*store, data_dir, tokens);

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    int bound_port = 0;
    // gRPC sets SO_REUSEPORT by default, which would let a second daemon
    // silently share a busy port; we want the bind to fail instead.
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.AddListeningPort(listen, credentials, &bound_port);
    // A spec may carry a packing of up to --max-packing-mb: room for it and the rest of the request,
    // so that one a little over the limit gets the limit's own message (spec_packing.h).
    builder.SetMaxReceiveMessageSize(static_cast<int>(
        std::min<std::int64_t>(std::max<std::int64_t>(4 << 20, limits.max_packing_bytes + (4 << 20)), INT32_MAX)));
    builder.RegisterService(&server_service);
    builder.RegisterService(&bridge_service);
    builder.RegisterService(&table_service);
    builder.RegisterService(&experiment_service);
    builder.RegisterService(&store_service);
    builder.RegisterService(&result_files_service);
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
    if (job_queue.uses_slurm())
      spdlog::info("pendulard {} ({}) serving on {}{}{}, jobs on Slurm (partition {}, {} CPU(s), time {}, work dir {}), "
                   "data in {}", pendular::kVersion, pendular::kGitRevision, bound, tls ? " (TLS)" : "",
                   tokens ? ", tokens required" : "", slurm.partition.empty() ? "default" : slurm.partition,
                   slurm.cpus_per_job, slurm.time_limit, slurm.work_dir, data_dir);
    else
      spdlog::info("pendulard {} ({}) serving on {}{}{} with {} worker(s), data in {}", pendular::kVersion,
                   pendular::kGitRevision, bound, tls ? " (TLS)" : "", tokens ? ", tokens required" : "", workers,
                   data_dir);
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
