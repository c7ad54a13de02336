// The live event stream of `hestia serve`: GET /api/v1/events as
// Server-Sent Events, and the one path that feeds it.
//
// The one path: a watcher thread polls the state file (StateStore::
// last_seq() on the knowledge base's own connection, every
// EventOptions::poll, see events.cpp) and, when any connection committed something (this server's own PUT, or a `hestia`
// CLI command on the same file), calls KnowledgeBase::sync() so the engine
// believes it, and only then publishes each new log record to every open
// stream. So the server's own changes and the CLI's reach the streams the
// same way, once each, in seq order, and a client that sees an event and
// then asks (GET /doors, /route) gets an answer that already includes it.
//
// Wire format (docs/serve.md): a durable record is
//     id: SEQ
//     event: KIND            (the log record's kind: door, hazard_added, ...)
//     data: {...}            (what `hestia log --json` prints for it: event_json())
// and a transient one (the robot's pose) has no id and is never logged.
// Comment lines (": ...") open the stream, beat every
// EventOptions::heartbeat on an idle stream, and say why a stream ends.
//
// Resume: a request with `Last-Event-ID: N` (or `?since=N`) first gets
// every record after N still in the log, read from the store page by page,
// then the live ones, without a gap or a duplicate (the subscription
// starts before the log is read; records are told apart by seq). If N is
// below what the retention policy deleted (StateStore::pruned_through()),
// the stream first says so: a comment ": gap: ..." and an event without
// an id, `event: gap`, data {"after": N, "pruned_through", "oldest_kept"}
// (0: the log is empty).
//
// Bounds: at most EventOptions::max_streams open streams (each holds one
// of cpp-httplib's pool threads for its life; the server sizes the pool
// as workers + max_streams, so streams never take a request's thread);
// one more is 503 too_many_streams. Each stream queues at most
// EventOptions::queue_limit records; a client that falls further behind
// is sent a last comment and dropped (it resumes with Last-Event-ID), so
// memory stays flat.
//
// Thread safety: every member may be called from any thread.
#pragma once

#include <httplib.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>

#include "hestia/kb/knowledge_base.hpp"

namespace hestia::controller::serve {

struct EventOptions {
  std::size_t max_streams = 64;                    // open streams at once
  std::size_t queue_limit = 1024;                  // records a stream may fall behind
  std::chrono::milliseconds poll{10};              // how often the watcher looks at the state file
  std::chrono::milliseconds heartbeat{15000};      // idle time before a ": heartbeat" comment
  std::chrono::milliseconds pose_interval{200};    // poses: at most one per interval (5 Hz)
};

class EventFeed {
 public:
  // `kb` must have a state store (the server opens it for writing) and
  // outlive the feed. Records already in the log when the feed is made are
  // not published live (a client gets them with Last-Event-ID). Problems
  // the watcher meets (a record the facts do not support, an unreadable
  // store) are warned about on `err`, once per record or problem.
  EventFeed(kb::KnowledgeBase& kb, EventOptions options, std::ostream& err);
  ~EventFeed();  // close()
  EventFeed(const EventFeed&) = delete;
  EventFeed& operator=(const EventFeed&) = delete;

  // Starts the watcher thread (once).
  void start();
  // Ends every open stream promptly (each gets a last comment and the end
  // of its chunked body), refuses new ones and joins the watcher. Call it
  // after httplib::Server::stop() so the connections then close instead
  // of waiting for another request. Idempotent.
  void close();

  // The handler of GET /api/v1/events (after authentication): a stream, or
  // 400 usage for a Last-Event-ID / since that is not a seq, or 503
  // too_many_streams.
  void serve(const httplib::Request& req, httplib::Response& res);

  // A transient robot pose (e.g. {"x","y","yaw","time"}, metres, radians,
  // map frame), streamed as event `pose` and never logged. At most one per
  // pose_interval: a pose that comes sooner replaces the one waiting, which
  // the watcher sends when its interval has passed, so the last pose of a
  // burst is never lost. (Nothing in `hestia serve` produces poses yet: the
  // controller loop on the real clock will.)
  void publish_pose(const nlohmann::ordered_json& pose);

  // Streams open now.
  std::size_t streams() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hestia::controller::serve
