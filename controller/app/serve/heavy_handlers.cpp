// hestia-full's handlers of the heavy endpoints (heavy_endpoints.hpp):
// GET /api/v1/plan and POST /api/v1/observations/cloud, over the code of
// `hestia plan` (plan_answer.hpp) and `hestia perceive` (perceive_run.hpp).
// Compiled into hestia_app_heavy only.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <semaphore>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "errors.hpp"
#include "heavy.hpp"
#include "heavy_endpoints.hpp"
#include "house_picture.hpp"
#include "perceive_run.hpp"
#include "plan_answer.hpp"
#include "temp_dir.hpp"

namespace hestia::controller::serve {
namespace {

namespace fs = std::filesystem;
namespace nav = hestia::navigation;
namespace hp = hestia::perception;

// How many of a kind of work run at once: each plan or cloud keeps a core
// busy for tens to hundreds of milliseconds (docs/benchmarks.md), and this
// machine has two, shared with the cheap requests (route p99 goal 5 ms).
// One more than that is refused at once, 503 busy with Retry-After: a
// waiting request would hold a worker thread and its client's connection
// for as long as the others take.
class Gate {
 public:
  explicit Gate(std::ptrdiff_t at_once) : free_(at_once) {}
  // A pass for one piece of work, given back when it goes.
  class Pass {
   public:
    explicit Pass(Gate& g) : g_(&g) {}
    Pass(Pass&& o) noexcept : g_(std::exchange(o.g_, nullptr)) {}
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;
    Pass& operator=(Pass&&) = delete;
    ~Pass() {
      if (g_) g_->free_.release();
    }

   private:
    Gate* g_;
  };
  // A pass, or RequestError 503 "busy" (Retry-After: 1 on `res`) naming `what`.
  Pass enter(httplib::Response& res, const std::string& what, std::ptrdiff_t at_once) {
    if (free_.try_acquire()) return Pass(*this);
    res.set_header("Retry-After", "1");
    throw RequestError(503, "busy",
                       std::to_string(at_once) + " " + what + " already running, the most this server runs at once",
                       "send it again after the Retry-After seconds", {{"at_once", at_once}});
  }

 private:
  std::counting_semaphore<8> free_;
};

constexpr std::ptrdiff_t kPlansAtOnce = 2;   // two cores
constexpr std::ptrdiff_t kCloudsAtOnce = 1;  // save_zones() merges against what is stored: one at a time
// The planner's time limit: time_budget is its hard bound per segment
// (planner.hpp), so a plan takes at most segments x this.
constexpr double kMaxTimeBudget = 2.0;

// The parameters of the query string only: a body sent with curl's default
// type (application/x-www-form-urlencoded) is parsed into req.params too,
// and a point cloud is no parameter.
class Query {
 public:
  explicit Query(const httplib::Request& req) : where_(req.method + " " + req.path) {
    const auto q = req.target.find('?');
    if (q != std::string::npos) httplib::detail::parse_query_text(req.target.substr(q + 1), params_);
  }
  bool has(const char* name) const { return params_.count(name) > 0; }
  std::string text(const char* name) const {
    const auto it = params_.find(name);
    return it == params_.end() ? std::string() : it->second;
  }
  // The parameters must be among `known` (a misspelt one would be silently
  // ignored otherwise); UsageError naming it.
  void only(const std::vector<std::string>& known, const std::string& example) const {
    for (const auto& [name, value] : params_) {
      if (std::find(known.begin(), known.end(), name) != known.end()) continue;
      std::string names;
      for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
      throw UsageError("unknown parameter '" + name + "' of " + where_,
                       "its parameters are " + names + ", e.g. " + example, "usage", {{"parameter", name}});
    }
  }
  std::string required(const char* name, const std::string& example) const {
    const std::string v = text(name);
    if (v.empty())
      throw UsageError(where_ + " needs the parameter " + name, "e.g. " + example, "usage", {{"parameter", name}});
    return v;
  }
  // A number within [lo, hi] (a whole one if `whole`); `fallback` when absent.
  double number(const char* name, double lo, double hi, double fallback, bool whole = false) const {
    if (!has(name)) return fallback;
    const std::string t = text(name);
    double v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !(v >= lo && v <= hi) ||
        (whole && v != static_cast<double>(static_cast<long long>(v)))) {
      std::ostringstream range;
      range << (whole ? "a whole number" : "a number") << " from " << lo << " to " << hi;
      throw UsageError(std::string(name) + " must be " + range.str() + ", not '" + t + "'", {}, "usage",
                       {{"parameter", name}});
    }
    return v;
  }
  // A flag: true or false (absent: false).
  bool flag(const char* name) const {
    if (!has(name)) return false;
    const std::string t = text(name);
    if (t != "true" && t != "false")
      throw UsageError(std::string(name) + " must be true or false, not '" + t + "'", {}, "usage",
                       {{"parameter", name}});
    return t == "true";
  }

 private:
  std::string where_;
  httplib::Params params_;
};

// The house's occupancy map, loaded once: again only when the facts name
// another map file or the file's time changes (a PUT of the facts may do
// either).
class MapCache {
 public:
  std::shared_ptr<const nav::OccupancyMap> get(const std::string& file) {
    std::error_code ec;
    const auto time = fs::last_write_time(file, ec);
    const std::lock_guard lock(mu_);
    if (!map_ || file != file_ || time != time_) {
      map_ = std::make_shared<const nav::OccupancyMap>(load_map(file));  // throws InputError map_error
      file_ = file;
      time_ = time;
    }
    return map_;
  }

 private:
  std::mutex mu_;
  std::string file_;
  fs::file_time_type time_{};
  std::shared_ptr<const nav::OccupancyMap> map_;
};

void plan(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo&) {
  static Gate gate(kPlansAtOnce);
  static MapCache maps;
  const std::string example = "/api/v1/plan?from=kitchen&to=bedroom";
  const Query q(req);
  q.only({"from", "to", "robot_radius", "unknown_free", "attempts", "time_budget"}, example);
  PlanRequest r;
  r.from = q.required("from", example);
  r.to = q.required("to", example);
  r.robot_radius = q.number("robot_radius", 0, 10, r.robot_radius);
  r.unknown_free = q.flag("unknown_free");
  r.attempts = static_cast<int>(q.number("attempts", 1, 64, r.attempts, /*whole=*/true));
  r.time_budget = q.number("time_budget", 1e-3, kMaxTimeBudget, r.time_budget);
  const Gate::Pass pass = gate.enter(res, "plans", kPlansAtOnce);
  kb::Engine& e = h.kb.engine();
  const std::string file = map_path(e, "");
  if (file.empty())
    throw InputError("no_map", "the house has no map/1 fact: there is no occupancy map to plan on",
                     "add map('FILE.yaml') to the house's facts (a ROS map_server YAML)", nullptr, 409);
  std::shared_ptr<const nav::OccupancyMap> map;
  // The CLI's warnings (a node passed without a waypoint, a hazard shape
  // it cannot plan around) change nothing in the answer; not logged here.
  std::ostringstream warnings;
  const PlanAnswer p = plan_answer(e, r, [&]() -> const nav::OccupancyMap& { return *(map = maps.get(file)); },
                                   warnings);
  // No route: the no-route object of GET /api/v1/route, 422.
  send_json(res, p.route.found ? 200 : 422, p.to_json());
}

void cloud(House& h, const httplib::Request& req, httplib::Response& res, const TokenInfo& who) {
  static Gate gate(kCloudsAtOnce);
  const std::string example = "/api/v1/observations/cloud?pose=1,0,1.2,0,0.7,0&optical=true (the body a PCD file)";
  const Query q(req);
  q.only({"door", "pose", "optical", "dry_run", "ttl", "baseline"}, example);
  const std::string door = q.text("door"), pose_text = q.text("pose");
  if (q.has("door") && door.empty())
    throw UsageError("door must name a door, e.g. door=door_one", {}, "usage", {{"parameter", "door"}});
  if (q.has("pose") && !parse_number_list(pose_text, 6))
    throw UsageError("pose '" + pose_text + "': expected six numbers x,y,z,roll,pitch,yaw (metres, radians)",
                     "e.g. pose=1,0,1.2,0,0.7,0; without it, the PCD's VIEWPOINT", "usage", {{"parameter", "pose"}});
  const bool optical = q.flag("optical"), dry_run = q.flag("dry_run"), baseline = q.flag("baseline");
  const double ttl = q.number("ttl", 0, 1e9, -1);
  if (!door.empty() && (q.has("ttl") || q.has("baseline")))
    throw UsageError("ttl and baseline are for hazards, not with door=", {}, "usage", {{"parameter", "door"}});
  if (req.body.empty())
    throw UsageError("the request body is empty: it must be a PCD point cloud", "send e.g. --data-binary @scan.pcd",
                     "invalid_body", {{"field", "body"}});
  const Gate::Pass pass = gate.enter(res, "point clouds", kCloudsAtOnce);
  // The PCD reader reads files: the body goes into one of our own, and
  // the reader's messages name it as the client knows it.
  const TempDir tmp("hestia-serve", "for the posted point cloud");
  const fs::path file = tmp.path() / "body.pcd";
  {
    std::ofstream out(file, std::ios::binary);
    out.write(req.body.data(), static_cast<std::streamsize>(req.body.size()));
    if (!out.flush()) throw kb::Error("cannot write the posted point cloud to " + file.string());
  }
  hp::SensorPose pose;
  hp::Cloud points;
  try {
    pose = sensor_pose(pose_text, "pose", optical, file);
    points = read_cloud(file);
  } catch (const InputError& e) {
    std::string message = e.what();
    for (std::size_t at; (at = message.find(file.string())) != std::string::npos;)
      message.replace(at, file.string().size(), "body");
    throw InputError(e.code(), message, "send a PCD v0.7 file (ASCII, binary or binary_compressed) as the body",
                     {{"field", "body"}}, 400);
  }
  const std::string source = "token:" + who.name + "/" + kPerceptionSource;
  if (!door.empty()) {
    std::ostringstream notes;  // "no door_width/2, assuming ...": the CLI's note, not part of the answer
    const DoorToSee d = door_to_see(h.kb.engine(), door, notes);
    const SeenDoor s = see_door(h.kb, door, d, points, pose, dry_run, source);  // committed, believed, announced
    return send_json(res, 200, s.to_json(door, d.previous, source, !dry_run));
  }
  const DetectedZones found = detect_zones(points, pose, hp::OgtParams{}, baseline, "body");
  const SavedZones saved = save_zones(h.kb, found, ttl, dry_run, source);
  send_json(res, 200,
            {{"zones", saved.list}, {"removed", saved.removed}, {"expired", saved.expired},
             {"floor_found", found.ogt.floor_found}, {"notes", found.notes}, {"source", source},
             {"saved", !dry_run}});
}

}  // namespace

void register_heavy_endpoints() { set_heavy_endpoints({plan, cloud}); }

}  // namespace hestia::controller::serve
