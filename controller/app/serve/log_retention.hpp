// The event log's retention inside `hestia serve`: the policy
// (kb::Retention, state_store.hpp) applied once at start and then every
// `every`, on a thread of its own, so a long prune never holds a request:
// StateStore::prune_events deletes in batches and releases the store's
// lock between them (a request waits at most one batch). What was pruned
// is logged (ServerLog, event "retention"); a failure is a warning and
// the next turn tries again.
//
// Thread safety: start() and stop() from one thread (the server's).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "hestia/kb/knowledge_base.hpp"
#include "server_log.hpp"

namespace hestia::controller::serve {

class LogRetention {
 public:
  // `kb` (with a writable state store) and `log` outlive this.
  LogRetention(kb::KnowledgeBase& kb, kb::Retention policy, std::chrono::seconds every, ServerLog& log);
  ~LogRetention();  // stop()
  LogRetention(const LogRetention&) = delete;
  LogRetention& operator=(const LogRetention&) = delete;

  void start();
  // Ends the thread; a prune under way stops after its current batch
  // (Retention::cancel), so stopping the server never waits for it.
  void stop();

 private:
  void run();
  void once();

  kb::KnowledgeBase& kb_;
  kb::Retention policy_;
  const std::chrono::seconds every_;
  ServerLog& log_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::atomic<bool> cancel_{false};  // ends a prune under way after its batch
  std::thread thread_;
};

}  // namespace hestia::controller::serve
