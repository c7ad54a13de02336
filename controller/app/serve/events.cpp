#include "events.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "errors.hpp"
#include "state_json.hpp"

namespace hestia::controller::serve {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kPage = 256;  // log records read at once, by the watcher and by a resuming stream
// A waiting stream wakes at least this often, so it notices cpp-httplib's
// own stop even if close() was not called.
constexpr auto kWake = std::chrono::milliseconds(250);

// One SSE frame, rendered once and shared by every stream's queue.
struct Frame {
  std::int64_t seq = 0;  // 0: transient (no id)
  std::shared_ptr<const std::string> text;
};

std::string durable_text(const kb::Event& ev) {
  // One line of JSON (dump() escapes every newline); invalid UTF-8 cannot
  // reach the store, but a stream must not throw for it.
  return "id: " + std::to_string(ev.seq) + "\nevent: " + ev.kind + "\ndata: " +
         event_json(ev).dump(-1, ' ', false, json::error_handler_t::replace) + "\n\n";
}

struct Subscriber {
  std::deque<Frame> queue;  // at most EventOptions::queue_limit
  bool overflowed = false;  // fell behind: the stream ends
};

// The state of one open stream, owned by its content provider.
struct Stream {
  std::shared_ptr<Subscriber> sub;
  std::optional<std::int64_t> cursor;  // the last seq sent, or resumed after
  bool caught_up = true;               // false while the log is being replayed to it
  bool opened = false;
  std::string gap;         // sent after the opening comment: records the retention policy deleted
  Clock::time_point beat;  // when a heartbeat is due
};

// A seq as Last-Event-ID or ?since= give it: digits only.
std::int64_t parse_seq(const std::string& text, const char* what) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
    throw UsageError(std::string(what) + " '" + text + "' is not an event's sequence number",
                     "give the id of the last event received, e.g. Last-Event-ID: 41 or ?since=41 "
                     "(0: the whole log)");
  return std::stoll(text);
}

}  // namespace

struct EventFeed::Impl {
  Impl(kb::KnowledgeBase& k, EventOptions opt, std::ostream& e) : kb(k), o(opt), err(e) {}

  kb::KnowledgeBase& kb;
  const EventOptions o;
  std::ostream& err;

  mutable std::mutex mu;        // everything below
  std::condition_variable cv;   // a subscriber has frames, or the feed closed
  std::condition_variable stop_cv;  // wakes the watcher at close()
  std::vector<std::shared_ptr<Subscriber>> subs;
  bool closed = false;
  std::int64_t published = 0;  // the highest seq published (the engine believes it)
  Clock::time_point last_pose{};
  std::shared_ptr<const std::string> pending_pose;
  std::thread watcher;
  std::string last_problem;  // the watcher's last warning, not repeated

  // Queues `f` for every stream; a stream over its limit is dropped (its
  // queue freed). Called with `mu` held.
  void push(const Frame& f) {
    for (auto& s : subs) {
      if (s->overflowed) continue;
      if (s->queue.size() >= o.queue_limit) {
        s->overflowed = true;
        s->queue.clear();
        continue;
      }
      s->queue.push_back(f);
    }
  }

  void warn(const std::string& message) {
    std::lock_guard lock(mu);
    err << "hestia: warning: " << message << std::endl;
  }

  // Publishes the pending pose if its interval has passed. Called with `mu` held.
  void flush_pose(Clock::time_point now) {
    if (!pending_pose || now - last_pose < o.pose_interval) return;
    push({0, std::move(pending_pose)});
    pending_pose.reset();
    last_pose = now;
    cv.notify_all();
  }

  // Reads what was committed after `seen`, has the engine believe it
  // (KnowledgeBase::sync) and publishes it; returns the new `seen`.
  std::int64_t follow(const kb::StateStore& store, std::int64_t seen) {
    const std::int64_t last = store.last_seq();
    while (last > seen) {
      const kb::KnowledgeBase::Synced s = kb.sync(seen, kPage);
      for (const auto& note : s.notes) warn(note.message);
      {
        std::lock_guard lock(mu);
        for (const kb::Event& ev : s.events)
          if (ev.seq > published) {
            push({ev.seq, std::make_shared<const std::string>(durable_text(ev))});
            published = ev.seq;
          }
      }
      cv.notify_all();
      if (s.events.size() < kPage) {
        // All read up to now; seqs above the last event were deleted
        // (forget_person) or are newer than `last`.
        return std::max(last, s.events.empty() ? seen : s.events.back().seq);
      }
      seen = s.events.back().seq;
    }
    return seen;
  }

  void watch() {
    // The knowledge base's own connection, not a second one: a second
    // StateStore would be safe for the locks (state_store.hpp) but is a
    // second connection to keep. A poll is one small read
    // (sqlite_sequence) under the store's mutex.
    const kb::StateStore& store = *kb.store();
    std::unique_lock lock(mu);
    std::int64_t seen = published;
    while (!closed) {
      stop_cv.wait_for(lock, o.poll, [&] { return closed; });
      if (closed) break;
      lock.unlock();
      try {
        seen = follow(store, seen);
        last_problem.clear();
      } catch (const std::exception& e) {
        // The store is unreadable for now (locked past the busy timeout,
        // disk trouble): say so once and try again at the next poll.
        const std::string problem = std::string("the event stream cannot follow the state file: ") + e.what();
        if (problem != last_problem) warn(problem);
        last_problem = problem;
      }
      lock.lock();
      flush_pose(Clock::now());
    }
  }

  std::shared_ptr<Subscriber> subscribe() {
    std::lock_guard lock(mu);
    if (closed)
      throw CommandError("stopping", "the server is stopping", "reconnect when it is back", {}, kInputError, 503);
    if (subs.size() >= o.max_streams)
      throw CommandError("too_many_streams",
                         std::to_string(subs.size()) + " event streams are open, the most this server allows",
                         "close a stream, or start the server with a larger --max-streams",
                         {{"max_streams", o.max_streams}}, kInputError, 503);
    subs.push_back(std::make_shared<Subscriber>());
    return subs.back();
  }

  void unsubscribe(const std::shared_ptr<Subscriber>& s) {
    std::lock_guard lock(mu);
    std::erase(subs, s);
  }

  // One turn of a stream's content provider: the opening comment, a page
  // of the log it missed, or what was published since (waiting for it up
  // to the next heartbeat). False: the client is gone.
  bool pump(Stream& st, httplib::DataSink& sink) {
    auto write = [&](const std::string& text) { return text.empty() || sink.write(text.data(), text.size()); };
    try {
      if (!st.opened) {
        st.opened = true;
        st.beat = Clock::now() + o.heartbeat;
        return write(": hestia events\nretry: 1000\n\n" + st.gap);
      }
      if (!st.caught_up) {
        std::int64_t upto = 0;
        {
          std::lock_guard lock(mu);
          upto = published;  // later records come through the queue
        }
        std::string out;
        const std::vector<kb::Event> page = kb.store()->events_after(*st.cursor, kPage);
        for (const kb::Event& ev : page) {
          if (ev.seq > upto) break;
          out += durable_text(ev);
          st.cursor = ev.seq;
        }
        if (page.size() < kPage || page.back().seq > upto) st.caught_up = true;
        return write(out);
      }
      std::deque<Frame> got;
      bool dropped = false, ending = false;
      {
        std::unique_lock lock(mu);
        cv.wait_until(lock, std::min(st.beat, Clock::now() + kWake),
                      [&] { return !st.sub->queue.empty() || st.sub->overflowed || closed; });
        got.swap(st.sub->queue);
        dropped = st.sub->overflowed;
        ending = closed;
      }
      std::string out;
      for (const Frame& f : got) {
        if (f.seq > 0 && st.cursor && f.seq <= *st.cursor) continue;  // already sent from the log
        out += *f.text;
        if (f.seq > 0) st.cursor = f.seq;
      }
      if (dropped)
        out += ": dropped: this client fell more than " + std::to_string(o.queue_limit) +
               " events behind; reconnect with Last-Event-ID: " + (st.cursor ? std::to_string(*st.cursor) : "0") +
               " for the rest\n\n";
      else if (ending)
        out += ": the server is stopping\n\n";
      else if (out.empty() && Clock::now() >= st.beat)
        out = ": heartbeat\n\n";
      if (!out.empty()) {
        if (!write(out)) return false;
        st.beat = Clock::now() + o.heartbeat;
      }
      if (dropped || ending) sink.done();
      return true;
    } catch (const std::exception& e) {
      // Nothing may escape into cpp-httplib's thread: end the stream.
      std::string text = e.what();
      std::replace(text.begin(), text.end(), '\n', ' ');
      write(": error: " + text + "\n\n");
      sink.done();
      return true;
    }
  }
};

EventFeed::EventFeed(kb::KnowledgeBase& kb, EventOptions options, std::ostream& err)
    : impl_(std::make_unique<Impl>(kb, options, err)) {
  if (!kb.store()) throw kb::Error("the event stream needs a state file");
  impl_->published = kb.store()->last_seq();
}

EventFeed::~EventFeed() { close(); }

void EventFeed::start() {
  std::lock_guard lock(impl_->mu);
  if (impl_->watcher.joinable() || impl_->closed) return;
  impl_->watcher = std::thread([this] { impl_->watch(); });
}

void EventFeed::close() {
  {
    std::lock_guard lock(impl_->mu);
    impl_->closed = true;
  }
  impl_->cv.notify_all();
  impl_->stop_cv.notify_all();
  if (impl_->watcher.joinable() && impl_->watcher.get_id() != std::this_thread::get_id()) impl_->watcher.join();
}

void EventFeed::serve(const httplib::Request& req, httplib::Response& res) {
  auto st = std::make_shared<Stream>();
  if (const std::string id = req.get_header_value("Last-Event-ID"); !id.empty())
    st->cursor = parse_seq(id, "Last-Event-ID");
  else if (req.has_param("since"))
    st->cursor = parse_seq(req.get_param_value("since"), "since");
  st->caught_up = !st->cursor;
  // Resuming from before what the retention policy kept: say so plainly,
  // before the records that are still there (docs/serve.md).
  if (st->cursor) {
    const kb::StateStore& store = *impl_->kb.store();
    if (const std::int64_t through = store.pruned_through(); *st->cursor < through) {
      const std::int64_t oldest = store.first_seq();
      st->gap = ": gap: the records after " + std::to_string(*st->cursor) + " up to " + std::to_string(through) +
                " were deleted by the event log's retention policy; the oldest kept is " +
                (oldest > 0 ? std::to_string(oldest) : std::string("none")) + "\nevent: gap\ndata: " +
                json{{"after", *st->cursor}, {"pruned_through", through}, {"oldest_kept", oldest}}.dump() + "\n\n";
    }
  }
  // Subscribed before the log is read: a record committed meanwhile is in
  // the queue, the log, or both (then sent once, by seq).
  st->sub = impl_->subscribe();
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");  // proxies (nginx) must not buffer a stream
  Impl* impl = impl_.get();
  std::shared_ptr<Subscriber> sub = st->sub;
  res.set_chunked_content_provider(
      "text/event-stream", [impl, st](std::size_t, httplib::DataSink& sink) { return impl->pump(*st, sink); },
      [impl, sub](bool) { impl->unsubscribe(sub); });
}

void EventFeed::publish_pose(const nlohmann::ordered_json& pose) {
  auto text = std::make_shared<const std::string>(
      "event: pose\ndata: " + pose.dump(-1, ' ', false, json::error_handler_t::replace) + "\n\n");
  std::lock_guard lock(impl_->mu);
  if (impl_->closed) return;
  impl_->pending_pose = std::move(text);  // replaces one still waiting
  impl_->flush_pose(Clock::now());
}

std::size_t EventFeed::streams() const {
  std::lock_guard lock(impl_->mu);
  return impl_->subs.size();
}

}  // namespace hestia::controller::serve
