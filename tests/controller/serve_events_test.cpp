// The event feed of `hestia serve` in process (controller/app/serve/
// events.hpp): the GET /api/v1/events handler called directly and its
// content provider driven with a DataSink that keeps what it is given, on
// a real KnowledgeBase and a real state file. What HTTP cannot show
// reliably: a client that reads nothing is dropped when it falls behind,
// with a last comment, instead of being buffered for.
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>

#include "hestia/kb/knowledge_base.hpp"
#include "serve/events.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using hestia::controller::serve::EventFeed;
using hestia::controller::serve::EventOptions;

TEST(EventFeed, AStreamThatFallsBehindIsDroppedWithALastComment) {
  const fs::path dir = fs::temp_directory_path() / ("hestia_event_feed_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    hestia::kb::KnowledgeBase kb({{}, dir / "state.db", false});
    std::ostringstream err;
    EventOptions o;
    o.queue_limit = 3;
    o.poll = 5ms;
    EventFeed feed(kb, o, err);
    feed.start();
    {
      httplib::Request req;
      httplib::Response res;
      feed.serve(req, res);
      ASSERT_TRUE(res.content_provider_);
      EXPECT_EQ(feed.streams(), 1u);
      std::string got;
      bool done = false;
      httplib::DataSink sink;
      sink.write = [&](const char* d, std::size_t n) {
        got.append(d, n);
        return true;
      };
      sink.done = [&] { done = true; };
      sink.is_writable = [] { return true; };
      ASSERT_TRUE(res.content_provider_(0, 0, sink));
      EXPECT_EQ(got.rfind(": hestia events\n", 0), 0u) << got;
      // Two changes while the client reads: both come.
      kb.set_door_state("door_one", "closed", "test", 1.0);
      kb.set_door_state("door_one", "open", "test", 2.0);
      for (int i = 0; i < 100 && got.find("id: 2\n") == std::string::npos; ++i)
        ASSERT_TRUE(res.content_provider_(0, 0, sink));
      EXPECT_NE(got.find("id: 1\nevent: door\n"), std::string::npos) << got;
      EXPECT_NE(got.find("id: 2\nevent: door\n"), std::string::npos) << got;
      // Five while it reads nothing: over its limit of three.
      got.clear();
      for (int i = 0; i < 5; ++i) kb.set_door_state("door_two", i % 2 ? "open" : "closed", "test", 3.0 + i);
      std::this_thread::sleep_for(500ms);  // the watcher polls every 5 ms
      ASSERT_TRUE(res.content_provider_(0, 0, sink));
      EXPECT_TRUE(done);
      EXPECT_EQ(got.find("id: "), std::string::npos) << got;  // its queue was let go
      EXPECT_NE(got.find(": dropped: this client fell more than 3 events behind; reconnect with Last-Event-ID: 2"),
                std::string::npos)
          << got;
    }  // the response ends: its stream is released
    EXPECT_EQ(feed.streams(), 0u);
    EXPECT_EQ(err.str(), "");
  }
  fs::remove_all(dir);
}

}  // namespace
