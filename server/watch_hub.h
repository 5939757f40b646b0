// WatchJob streams without a thread each: every open stream is a gRPC
// callback reactor, and one hub thread looks at all of them, waking on each
// progress update (and every quarter second, for the store's view of queued
// jobs starting or jobs ending). The number of open streams is capped.
#pragma once

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "job_queue.h"
#include "pendular/v1/experiments.grpc.pb.h"
#include "store.h"

namespace pendular::server {

class WatchHub {
 public:
  WatchHub(Store& store, JobQueue& queue, int max_watchers, std::string data_dir);
  ~WatchHub();
  WatchHub(const WatchHub&) = delete;
  WatchHub& operator=(const WatchHub&) = delete;

  // The reactor for one WatchJob call: NOT_FOUND for an unknown job,
  // RESOURCE_EXHAUSTED past the cap, else a stream that ends with the job.
  grpc::ServerWriteReactor<pendular::v1::JobProgress>* open(grpc::CallbackServerContext* ctx,
                                                            const pendular::v1::WatchJobRequest* req);
  // Ends every open stream (UNAVAILABLE: the daemon is stopping) and the hub thread.
  void stop();
  int open_streams() const;

  // Wakes the hub thread (a progress update, or a stream ready to write again).
  void wake();

 private:
  class Watcher;
  void loop();
  void remove(Watcher* w);

  Store& store_;
  JobQueue& queue_;
  const int max_watchers_;
  const std::string data_dir_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool woken_ = false;
  std::set<Watcher*> watchers_;
  std::thread thread_;
};

}  // namespace pendular::server
