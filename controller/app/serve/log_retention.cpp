#include "log_retention.hpp"

#include <cmath>

#include "retention.hpp"

namespace hestia::controller::serve {

LogRetention::LogRetention(kb::KnowledgeBase& kb, kb::Retention policy, std::chrono::seconds every, ServerLog& log)
    : kb_(kb), policy_(policy), every_(every), log_(log) {
  policy_.cancel = &cancel_;
}

LogRetention::~LogRetention() { stop(); }

void LogRetention::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void LogRetention::stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  cancel_ = true;
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LogRetention::once() {
  try {
    const kb::PrunedEvents p = kb_.prune_events(policy_, kb::KnowledgeBase::now());
    if (p.by_age + p.by_size > 0) log_.info("retention", pruned_text(p), pruned_json(p));
  } catch (const std::exception& e) {
    log_.warn(std::string("the event log's retention policy failed (tried again in ") +
              std::to_string(every_.count()) + " s): " + e.what());
  }
}

void LogRetention::run() {
  std::unique_lock lock(mu_);
  while (!stopping_) {
    lock.unlock();
    once();
    lock.lock();
    cv_.wait_for(lock, every_, [&] { return stopping_; });
  }
}

}  // namespace hestia::controller::serve
