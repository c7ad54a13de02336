#include "hestia/navigation/rooms.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <map>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace hestia::navigation {

namespace {

void check(const RoomOptions& o) {
  if (!(o.door_width > 0) || !std::isfinite(o.door_width))
    throw std::invalid_argument("door width must be a finite number > 0 (metres)");
  if (!(o.min_persistence >= 0) || !std::isfinite(o.min_persistence))
    throw std::invalid_argument("minimum persistence must be a finite number >= 0 (metres)");
  if (!(o.min_clearance >= 0) || !std::isfinite(o.min_clearance))
    throw std::invalid_argument("minimum clearance must be a finite number >= 0 (metres)");
  if (!(o.small_obstacle >= 0) || !std::isfinite(o.small_obstacle))
    throw std::invalid_argument("small obstacle size must be a finite number >= 0 (metres)");
  if (!(o.min_core_area >= 0) || !std::isfinite(o.min_core_area))
    throw std::invalid_argument("minimum core area must be a finite number >= 0 (square metres)");
  if (!(o.min_door_width >= 0) || !std::isfinite(o.min_door_width))
    throw std::invalid_argument("minimum door width must be a finite number >= 0 (metres)");
}

constexpr int kDr[4] = {-1, 1, 0, 0};
constexpr int kDc[4] = {0, 0, -1, 1};

// Priority flood of the seed labels over the free cells, highest clearance
// first; ties in insertion order, so the result is deterministic.
void flood(cv::Mat& labels, const cv::Mat& free, const cv::Mat& dist) {
  using Item = std::tuple<float, std::int64_t, int>;  // clearance, -sequence, cell index
  std::priority_queue<Item> q;
  std::int64_t seq = 0;
  const int cols = labels.cols;
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (labels.at<int>(r, c) > 0) q.emplace(dist.at<float>(r, c), -seq++, r * cols + c);
  while (!q.empty()) {
    const int idx = std::get<2>(q.top());
    q.pop();
    const int r = idx / cols, c = idx % cols;
    const int l = labels.at<int>(r, c);
    for (int k = 0; k < 4; ++k) {
      const int rr = r + kDr[k], cc = c + kDc[k];
      if (rr < 0 || cc < 0 || rr >= labels.rows || cc >= cols) continue;
      if (!free.at<std::uint8_t>(rr, cc) || labels.at<int>(rr, cc) != 0) continue;
      labels.at<int>(rr, cc) = l;
      q.emplace(dist.at<float>(rr, cc), -seq++, rr * cols + cc);
    }
  }
}

// Room seeds from the merge tree of the clearance's superlevel sets (0-dim
// persistence, union-find over the cells in order of decreasing clearance).
// When two parts of the floor meet at a saddle of clearance t, the younger
// part (lower peak) is a room of its own when it stands out: its peak is
// at least min_persistence above t, the passage is a doorway (2 t <=
// door_width) and its floor above t is at least min_core_area; the older
// part must stand out too, or already hold a room. Labels 1..n go to the
// seeds' peak cells in raster order; returns n.
int find_seeds(cv::Mat& labels, const cv::Mat& free, const cv::Mat& dist, const RoomOptions& o, double res) {
  const int cols = free.cols;
  const int total = free.rows * cols;
  std::vector<int> order;
  for (int i = 0; i < total; ++i)
    if (free.at<std::uint8_t>(i / cols, i % cols)) order.push_back(i);
  auto d = [&](int i) { return dist.at<float>(i / cols, i % cols); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return d(a) > d(b); });
  struct Part {
    float peak = 0;
    int peak_cell = 0;
    int area = 0;
    bool seeded = false;
  };
  std::vector<int> parent(static_cast<std::size_t>(total), -1);
  std::vector<Part> part(static_cast<std::size_t>(total));
  std::vector<char> seed(static_cast<std::size_t>(total), 0);
  auto find = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      auto& p = parent[static_cast<std::size_t>(i)];
      p = parent[static_cast<std::size_t>(p)];
      i = p;
    }
    return i;
  };
  const double min_cells = o.min_core_area / (res * res);
  auto stands_out = [&](const Part& p, float t) {
    return p.peak - t >= o.min_persistence && 2.0 * t <= o.door_width && p.area >= min_cells &&
           p.peak >= o.min_clearance;
  };
  for (const int i : order) {
    const float t = d(i);
    parent[static_cast<std::size_t>(i)] = i;
    part[static_cast<std::size_t>(i)] = {t, i, 1, false};
    const int r = i / cols, c = i % cols;
    for (int k = 0; k < 4; ++k) {
      const int rr = r + kDr[k], cc = c + kDc[k];
      if (rr < 0 || cc < 0 || rr >= free.rows || cc >= cols) continue;
      const int j = rr * cols + cc;
      if (parent[static_cast<std::size_t>(j)] < 0) continue;
      int a = find(i), b = find(j);
      if (a == b) continue;
      // a: the older part (higher peak; ties to the earlier cell).
      if (std::tie(part[static_cast<std::size_t>(b)].peak, part[static_cast<std::size_t>(a)].peak_cell) >
          std::tie(part[static_cast<std::size_t>(a)].peak, part[static_cast<std::size_t>(b)].peak_cell))
        std::swap(a, b);
      Part& pa = part[static_cast<std::size_t>(a)];
      Part& pb = part[static_cast<std::size_t>(b)];
      if (stands_out(pb, t) && (pa.seeded || stands_out(pa, t))) {
        if (!pb.seeded) seed[static_cast<std::size_t>(pb.peak_cell)] = 1;
        if (!pa.seeded) seed[static_cast<std::size_t>(pa.peak_cell)] = 1;
        pa.seeded = true;
      }
      pa.seeded = pa.seeded || pb.seeded;
      pa.area += pb.area;
      parent[static_cast<std::size_t>(b)] = a;
    }
  }
  // A part that never stood out beside another is one room (if big enough).
  for (const int i : order)
    if (find(i) == i && !part[static_cast<std::size_t>(i)].seeded &&
        part[static_cast<std::size_t>(i)].area >= min_cells && part[static_cast<std::size_t>(i)].peak >= o.min_clearance)
      seed[static_cast<std::size_t>(part[static_cast<std::size_t>(i)].peak_cell)] = 1;
  int n = 0;
  for (int i = 0; i < total; ++i)
    if (seed[static_cast<std::size_t>(i)]) labels.at<int>(i / cols, i % cols) = ++n;
  return n;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << (std::abs(v) < 0.005 ? 0.0 : v);
  return s.str();
}

std::string fmt_yaw(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << (std::abs(v) < 0.00005 ? 0.0 : v);
  return s.str();
}

std::string quoted_atom(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "'";
}

}  // namespace

std::string direction_of(Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  if (std::abs(dx) >= std::abs(dy)) return dx >= 0 ? "east" : "west";
  return dy >= 0 ? "north" : "south";
}

RoomSegmentation segment_rooms(const OccupancyMap& map, const RoomOptions& options) {
  check(options);
  RoomSegmentation out;
  const double res = map.resolution();
  const cv::Mat& v = map.values();
  cv::Mat free = cv::Mat::zeros(v.size(), CV_8UC1);
  for (int r = 0; r < v.rows; ++r)
    for (int c = 0; c < v.cols; ++c)
      if (v.at<std::int8_t>(r, c) == 0) free.at<std::uint8_t>(r, c) = 255;
  out.labels = cv::Mat::zeros(v.size(), CV_32SC1);
  if (v.empty()) return out;

  // The floor the rooms are cut from: free cells plus small obstacles
  // (chair and table legs make gaps that look like doorways): 8-connected
  // blobs of non-free cells that fit in a small_obstacle square, touch no
  // unknown cell and not the map's edge.
  cv::Mat floor = free.clone();
  if (options.small_obstacle > 0) {
    cv::Mat blocked = free == 0, blob_labels, stats, centroids;
    const int blobs = cv::connectedComponentsWithStats(blocked, blob_labels, stats, centroids, 8, CV_32S);
    std::vector<char> small(static_cast<std::size_t>(blobs), 0);
    for (int b = 1; b < blobs; ++b)
      small[static_cast<std::size_t>(b)] =
          std::max(stats.at<int>(b, cv::CC_STAT_WIDTH), stats.at<int>(b, cv::CC_STAT_HEIGHT)) * res <=
          options.small_obstacle;
    for (int r = 0; r < v.rows; ++r)
      for (int c = 0; c < v.cols; ++c) {
        const int b = blob_labels.at<int>(r, c);
        if (b && small[static_cast<std::size_t>(b)] &&
            (v.at<std::int8_t>(r, c) == -1 || r == 0 || c == 0 || r == v.rows - 1 || c == v.cols - 1))
          small[static_cast<std::size_t>(b)] = 0;
      }
    for (int r = 0; r < v.rows; ++r)
      for (int c = 0; c < v.cols; ++c)
        if (small[static_cast<std::size_t>(blob_labels.at<int>(r, c))] && blob_labels.at<int>(r, c))
          floor.at<std::uint8_t>(r, c) = 255;
  }

  // Clearance in metres, the outside of the map counted as a wall: over
  // the floor (for the cut) and over the free cells (for waypoints).
  auto clearance = [&](const cv::Mat& mask) {
    cv::Mat padded, d;
    cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, d, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    d = d(cv::Rect(1, 1, v.cols, v.rows)).clone();
    return cv::Mat(d * res);
  };
  const cv::Mat floor_dist = clearance(floor);
  const cv::Mat dist = clearance(free);

  const int rooms = find_seeds(out.labels, floor, floor_dist, options, res);
  flood(out.labels, floor, floor_dist);
  // Small obstacles are in no room.
  out.labels.setTo(0, free == 0);

  // Rooms: area, centroid, waypoint, region.
  std::vector<double> area(static_cast<std::size_t>(rooms) + 1, 0), sr(area), sc(area), best(area);
  for (int r = 0; r < v.rows; ++r)
    for (int c = 0; c < v.cols; ++c) {
      const auto l = static_cast<std::size_t>(out.labels.at<int>(r, c));
      if (!l) continue;
      area[l] += 1, sr[l] += r, sc[l] += c;
      best[l] = std::max(best[l], static_cast<double>(dist.at<float>(r, c)));
    }
  std::vector<CellIndex> spot(area.size(), CellIndex{-1, -1});
  std::vector<double> spot_d(area.size(), INFINITY);
  for (int r = 0; r < v.rows; ++r)
    for (int c = 0; c < v.cols; ++c) {
      const auto l = static_cast<std::size_t>(out.labels.at<int>(r, c));
      if (!l || dist.at<float>(r, c) < 0.8 * best[l]) continue;
      const double d = std::hypot(r - sr[l] / area[l], c - sc[l] / area[l]);
      if (d < spot_d[l]) spot_d[l] = d, spot[l] = {r, c};
    }
  for (int l = 1; l <= rooms; ++l) {
    const auto li = static_cast<std::size_t>(l);
    ProposedRoom room;
    room.name = "room_" + std::to_string(l);
    room.label = l;
    room.area_m2 = area[li] * res * res;
    const Point2 w = map.cell_center(spot[li]);
    room.waypoint = {w.x, w.y, 0};
    room.clearance_m = dist.at<float>(spot[li].row, spot[li].col);
    cv::Mat mask = out.labels == l;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const auto biggest = std::max_element(contours.begin(), contours.end(), [](const auto& x, const auto& y) {
      return std::abs(cv::contourArea(x)) < std::abs(cv::contourArea(y));
    });
    std::vector<cv::Point> poly;
    if (biggest != contours.end()) cv::approxPolyDP(*biggest, poly, 1.5, true);
    if (poly.size() < 3 && biggest != contours.end()) poly = *biggest;
    // A room of one row or column of cells: its bounding box instead.
    if (poly.size() < 3) {
      const cv::Rect b = cv::boundingRect(mask);
      poly = {{b.x, b.y}, {b.x + b.width, b.y}, {b.x + b.width, b.y + b.height}, {b.x, b.y + b.height}};
    }
    // Counter-clockwise in the map frame (the image's y axis points down).
    if (cv::contourArea(poly, true) < 0) std::reverse(poly.begin(), poly.end());
    for (const auto& p : poly) room.region.push_back(map.cell_center({p.y, p.x}));
    out.rooms.push_back(std::move(room));
  }

  // Doorways: boundary cells between two rooms (the cell on the lower
  // label's side), grouped per pair of rooms into 8-connected pieces.
  std::map<std::pair<int, int>, cv::Mat> boundary;
  for (int r = 0; r < v.rows; ++r)
    for (int c = 0; c < v.cols; ++c) {
      const int l = out.labels.at<int>(r, c);
      if (!l) continue;
      for (int k = 0; k < 4; ++k) {
        const int rr = r + kDr[k], cc = c + kDc[k];
        if (rr < 0 || cc < 0 || rr >= v.rows || cc >= v.cols) continue;
        const int m = out.labels.at<int>(rr, cc);
        if (m <= l) continue;
        cv::Mat& b = boundary[{l, m}];
        if (b.empty()) b = cv::Mat::zeros(v.size(), CV_8UC1);
        b.at<std::uint8_t>(r, c) = 255;
        b.at<std::uint8_t>(rr, cc) = 255;
      }
    }
  for (const auto& [pair, mask] : boundary) {
    cv::Mat piece_labels;
    const int pieces = cv::connectedComponents(mask, piece_labels, 8, CV_32S);
    struct Piece {
      std::vector<CellIndex> cells;
    };
    std::vector<Piece> ps(static_cast<std::size_t>(pieces));
    for (int r = 0; r < v.rows; ++r)
      for (int c = 0; c < v.cols; ++c)
        if (const int p = piece_labels.at<int>(r, c)) ps[static_cast<std::size_t>(p)].cells.push_back({r, c});
    for (int p = 1; p < pieces; ++p) {
      const auto& cells = ps[static_cast<std::size_t>(p)].cells;
      // Main axis of the piece (PCA of the cell centres), its extent along it.
      double mr = 0, mc = 0;
      for (const auto& q : cells) mr += q.row, mc += q.col;
      mr /= static_cast<double>(cells.size());
      mc /= static_cast<double>(cells.size());
      double srr = 0, scc = 0, src = 0;
      for (const auto& q : cells) {
        srr += (q.row - mr) * (q.row - mr);
        scc += (q.col - mc) * (q.col - mc);
        src += (q.row - mr) * (q.col - mc);
      }
      const double theta = 0.5 * std::atan2(2 * src, scc - srr);  // angle of the main axis (col, row)
      const double ax = std::cos(theta), ay = std::sin(theta);
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& q : cells) {
        const double t = (q.col - mc) * ax + (q.row - mr) * ay;
        lo = std::min(lo, t), hi = std::max(hi, t);
      }
      // The two-cell-thick band across the boundary: its extent plus one cell.
      const double width = (hi - lo + 1) * res;
      if (width < options.min_door_width) continue;
      // The middle of the doorway: the boundary cell with the most clearance.
      CellIndex at = cells.front();
      for (const auto& q : cells)
        if (floor_dist.at<float>(q.row, q.col) > floor_dist.at<float>(at.row, at.col) + 1e-6f) at = q;
      // Facing from room a into room b: the mean step from a's cells to b's.
      Point2 ca{0, 0}, cb{0, 0};
      int na = 0, nb = 0;
      for (const auto& q : cells) {
        const Point2 w = map.cell_center(q);
        if (out.labels.at<int>(q.row, q.col) == pair.first)
          ca.x += w.x, ca.y += w.y, ++na;
        else
          cb.x += w.x, cb.y += w.y, ++nb;
      }
      ProposedDoor d;
      d.a = out.rooms[static_cast<std::size_t>(pair.first - 1)].name;
      d.b = out.rooms[static_cast<std::size_t>(pair.second - 1)].name;
      const Point2 w = map.cell_center(at);
      double yaw = 0;
      if (na && nb) yaw = std::atan2(cb.y / nb - ca.y / na, cb.x / nb - ca.x / na);
      d.pose = {w.x, w.y, yaw};
      d.width_m = width;
      out.doors.push_back(std::move(d));
    }
  }
  // Door order: by the rooms they join (numerically), then top to bottom, left to right.
  auto room_no = [](const std::string& name) { return std::stoi(name.substr(5)); };
  std::stable_sort(out.doors.begin(), out.doors.end(), [&](const ProposedDoor& x, const ProposedDoor& y) {
    return std::tuple(room_no(x.a), room_no(x.b), -x.pose.y, x.pose.x) <
           std::tuple(room_no(y.a), room_no(y.b), -y.pose.y, y.pose.x);
  });
  for (std::size_t i = 0; i < out.doors.size(); ++i) out.doors[i].name = "door_" + std::to_string(i + 1);
  return out;
}

std::string draft_facts(const RoomSegmentation& seg, const DraftOptions& options) {
  std::ostringstream f;
  f << "% Draft house facts proposed from the occupancy map"
    << (options.source.empty() ? "" : " " + options.source) << "\n"
    << "% by `hestia map rooms`: " << seg.rooms.size() << " rooms, " << seg.doors.size() << " doorways.\n"
    << "%\n"
    << "% The names are placeholders (room_1, door_1, ...): rename them, every\n"
    << "% occurrence, to what the household calls them, then run `hestia check`.\n"
    << "% Regions are the free floor the segmentation gave each room; waypoints\n"
    << "% sit near room centres (with the most clearance) and in the middle of\n"
    << "% each doorway, facing from the first room into the second. Directions:\n"
    << "% the dominant axis of the displacement; costs: the straight-line\n"
    << "% distance in centimetres. Units: metres, radians, map frame.\n\n";
  if (!options.map_path.empty()) f << "map(" << quoted_atom(options.map_path) << ").\n\n";
  for (const auto& r : seg.rooms)
    f << "room(" << r.name << ").  % " << fmt(r.area_m2) << " m2 of free floor\n";
  if (!seg.doors.empty()) f << "\n";
  for (const auto& d : seg.doors) f << "door(" << d.name << ").\n";
  if (!seg.doors.empty()) f << "\n";
  for (const auto& d : seg.doors) f << "door_width(" << d.name << ", " << fmt(d.width_m) << ").\n";
  std::map<std::string, const ProposedRoom*> by_name;
  for (const auto& r : seg.rooms) by_name[r.name] = &r;
  if (!seg.doors.empty()) f << "\n";
  auto cost = [](Point2 a, Point2 b) {
    return std::max<long>(1, std::lround(std::hypot(b.x - a.x, b.y - a.y) * 100));
  };
  for (const auto& d : seg.doors) {
    const Point2 dp{d.pose.x, d.pose.y};
    const Pose2& wa = by_name.at(d.a)->waypoint;
    const Pose2& wb = by_name.at(d.b)->waypoint;
    const Point2 pa{wa.x, wa.y}, pb{wb.x, wb.y};
    f << "connection(" << d.a << ", " << d.name << ", " << direction_of(pa, dp) << ", " << cost(pa, dp) << ").\n";
    f << "connection(" << d.name << ", " << d.b << ", " << direction_of(dp, pb) << ", " << cost(dp, pb) << ").\n";
  }
  f << "\n";
  for (const auto& r : seg.rooms)
    f << "waypoint(" << r.name << ", " << fmt(r.waypoint.x) << ", " << fmt(r.waypoint.y) << ", 0.0).\n";
  for (const auto& d : seg.doors)
    f << "waypoint(" << d.name << ", " << fmt(d.pose.x) << ", " << fmt(d.pose.y) << ", " << fmt_yaw(d.pose.yaw)
      << ").\n";
  f << "\n";
  for (const auto& r : seg.rooms) {
    f << "region(" << r.name << ", [";
    for (std::size_t i = 0; i < r.region.size(); ++i)
      f << (i ? ", " : "") << (i && i % 4 == 0 ? "\n    " : "") << "point(" << fmt(r.region[i].x) << ", "
        << fmt(r.region[i].y) << ")";
    f << "]).\n";
  }
  return f.str();
}

}  // namespace hestia::navigation
