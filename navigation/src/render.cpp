#include "hestia/navigation/render.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <opencv2/freetype.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

namespace hestia::navigation {

namespace {

const cv::Scalar kFree(255, 255, 255), kOccupied(0, 0, 0), kUnknown(205, 205, 205);
const cv::Scalar kEdge(200, 120, 40), kNode(200, 120, 40), kOpen(40, 170, 40), kClosed(30, 30, 220),
    kUnknownDoor(0, 170, 240), kHazard(0, 140, 255), kPath(200, 0, 200), kText(20, 20, 20), kDoorText(20, 20, 140),
    kHazardText(0, 90, 200), kStart(160, 160, 0), kGoal(0, 0, 0), kWhite(255, 255, 255), kPanel(245, 245, 245),
    kBar(0, 0, 0), kNorth(60, 20, 20);

// Text in pixels high (the font's em size): door and hazard names, room
// names, the key.
constexpr double kHazardAlpha = 0.45;  // hazards' shade over the map
constexpr int kSmallText = 11, kRoomText = 14, kKeyText = 12;

// Names drawn in UTF-8 through FreeType, or, when the font cannot be
// loaded, through Hershey (ASCII only). Positions are the text's baseline
// start, as cv::putText's.
class Text {
 public:
  Text(const std::filesystem::path& font, std::vector<std::string>& warnings) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(font, ec)) {
      try {
        ft_ = cv::freetype::createFreeType2();
        ft_->loadFontData(font.string(), 0);
        return;
      } catch (const cv::Exception&) {
        ft_.reset();
      }
    }
    warnings.push_back("cannot load the font " + font.string() +
                       "; names are drawn in OpenCV's Hershey font, ASCII only (other letters as '?'): "
                       "install fonts-dejavu-core (scripts/install-deps.sh)");
  }
  bool freetype() const { return !ft_.empty(); }

  // Width and ascent (pixels above the baseline) of the text at `height`.
  cv::Size size(const std::string& text, int height) const {
    if (ft_) {
      int base = 0;
      const cv::Size s = ft_->getTextSize(text, height, -1, &base);
      return {s.width, s.height};
    }
    int base = 0;
    return cv::getTextSize(ascii(text), cv::FONT_HERSHEY_SIMPLEX, hershey_scale(height), 1, &base);
  }

  // The text with a white halo (so it reads over lines and tints).
  void put(cv::Mat& img, const std::string& text, cv::Point baseline, int height, const cv::Scalar& colour,
           bool halo = true) const {
    if (ft_) {
      // FreeType places the top of the text box at org (bottomLeftOrigin false).
      const cv::Point org = baseline - cv::Point(0, ascent(height));
      if (halo) ft_->putText(img, text, org, height, kWhite, 2, cv::LINE_AA, false);
      ft_->putText(img, text, org, height, colour, -1, cv::LINE_AA, false);
      return;
    }
    const std::string a = ascii(text);
    if (halo) cv::putText(img, a, baseline, cv::FONT_HERSHEY_SIMPLEX, hershey_scale(height), kWhite, 3, cv::LINE_AA);
    cv::putText(img, a, baseline, cv::FONT_HERSHEY_SIMPLEX, hershey_scale(height), colour, 1, cv::LINE_AA);
  }

 private:
  // DejaVu's ascent is about 0.76 em; FreeType2 draws the em box from org.
  static int ascent(int height) { return static_cast<int>(std::lround(height * 0.76)); }
  // Hershey simplex is about 22 px high at scale 1 (cap height + descent).
  static double hershey_scale(int height) { return height / 30.0; }
  // One '?' per non-ASCII code point (not per byte: Hershey would draw '??' for 'ó').
  static std::string ascii(const std::string& s) {
    std::string out;
    for (const unsigned char ch : s)
      if (ch < 0x80)
        out += static_cast<char>(ch);
      else if ((ch & 0xC0) != 0x80)
        out += '?';
    return out;
  }
  cv::Ptr<cv::freetype::FreeType2> ft_;
};

// The longest round length (1, 2, 5 x 10^k m) at most `max_px` long, and
// at least 0.1 m.
double round_length(double px_per_m, double max_px) {
  double best = 0.1;
  for (double decade = 0.1; decade <= 1000; decade *= 10)
    for (const double f : {1.0, 2.0, 5.0})
      if (f * decade * px_per_m <= max_px) best = f * decade;
  return best;
}

std::string metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, m < 1 ? "%.1f m" : "%.0f m", m);
  return buf;
}

struct View {
  const OccupancyMap& map;
  int scale;
  cv::Point2d offset;  // top-left of the crop, in map cells
  cv::Point px(double x, double y) const {
    const cv::Point2d p = map.world_to_image(x, y);
    return {static_cast<int>(std::lround((p.x - offset.x) * scale)),
            static_cast<int>(std::lround((p.y - offset.y) * scale))};
  }
};

// Light colours far apart for neighbouring labels (golden-angle hues).
cv::Vec3b pastel(int label) {
  const int hue = static_cast<int>(std::lround(std::fmod(label * 137.508, 360.0) / 2));  // OpenCV hue: 0..179
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 70, 250)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

}  // namespace

OccupancyMap blank_map_for(const Scene& scene, double resolution, double margin_m) {
  double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
  auto add = [&](double x, double y, double r) {
    min_x = std::min(min_x, x - r);
    max_x = std::max(max_x, x + r);
    min_y = std::min(min_y, y - r);
    max_y = std::max(max_y, y + r);
  };
  for (const auto& n : scene.nodes) add(n.x, n.y, 0);
  for (const auto& h : scene.hazards) {
    if (const auto* c = std::get_if<Circle>(&h.shape))
      add(c->x, c->y, c->radius);
    else
      for (const auto& p : std::get<Polygon>(h.shape).points) add(p.x, p.y, 0);
  }
  if (!std::isfinite(min_x)) min_x = min_y = -1, max_x = max_y = 1;
  // Room names are written to the right of their node: leave room for them.
  min_x -= margin_m, min_y -= margin_m, max_x += margin_m + 1.5, max_y += margin_m;
  const int cols = std::max(1, static_cast<int>(std::ceil((max_x - min_x) / resolution)));
  const int rows = std::max(1, static_cast<int>(std::ceil((max_y - min_y) / resolution)));
  MapMetadata meta;
  meta.resolution = resolution;
  meta.origin = {min_x, min_y, 0};
  return OccupancyMap(cv::Mat::zeros(rows, cols, CV_8SC1), meta);
}

Picture draw(const OccupancyMap& map, const Scene& scene, const RenderOptions& options) {
  Picture pic;
  const Text text(options.font_file, pic.warnings);
  pic.freetype = text.freetype();
  const int scale = std::max(1, options.scale);
  // Crop to the known cells, plus a margin.
  cv::Rect roi(0, 0, map.cols(), map.rows());
  if (options.crop) {
    int r0 = map.rows(), r1 = -1, c0 = map.cols(), c1 = -1;
    for (int r = 0; r < map.rows(); ++r)
      for (int c = 0; c < map.cols(); ++c)
        if (map.value({r, c}) != -1) {
          r0 = std::min(r0, r), r1 = std::max(r1, r), c0 = std::min(c0, c), c1 = std::max(c1, c);
        }
    if (r1 >= 0) {
      const int m = static_cast<int>(std::ceil(options.margin_m / map.resolution()));
      r0 = std::max(0, r0 - m), c0 = std::max(0, c0 - m);
      r1 = std::min(map.rows() - 1, r1 + m), c1 = std::min(map.cols() - 1, c1 + m);
      roi = cv::Rect(c0, r0, c1 - c0 + 1, r1 - r0 + 1);
    }
  }
  const bool tint = scene.room_labels.type() == CV_32SC1 && scene.room_labels.rows == map.rows() &&
                    scene.room_labels.cols == map.cols();
  bool any_free = false, any_occupied = false, any_unknown = false, any_tint = false;
  cv::Mat base(roi.height, roi.width, CV_8UC3);
  for (int r = 0; r < roi.height; ++r)
    for (int c = 0; c < roi.width; ++c) {
      const std::int8_t v = map.value({r + roi.y, c + roi.x});
      cv::Scalar col = v == 0 ? kFree : v == 100 ? kOccupied : v == -1 ? kUnknown : cv::Scalar(255 - 2.5 * v, 255 - 2.5 * v, 255 - 2.5 * v);
      (v == 0 ? any_free : v == 100 ? any_occupied : any_unknown) = true;
      base.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(col[0]), static_cast<uchar>(col[1]), static_cast<uchar>(col[2]));
      if (tint && v == 0)
        if (const int l = scene.room_labels.at<int>(r + roi.y, c + roi.x); l > 0) {
          base.at<cv::Vec3b>(r, c) = pastel(l);
          any_tint = true;
        }
    }
  cv::Mat img;
  cv::resize(base, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const View view{map, scale, cv::Point2d(roi.x, roi.y)};
  const double px_per_m = scale / map.resolution();

  // Hazards, shaded (blended) so the map shows through.
  cv::Mat overlay = img.clone();
  for (const auto& h : scene.hazards) {
    if (const auto* c = std::get_if<Circle>(&h.shape)) {
      cv::circle(overlay, view.px(c->x, c->y), std::max(1, static_cast<int>(std::lround(c->radius * px_per_m))),
                 kHazard, cv::FILLED, cv::LINE_AA);
    } else {
      std::vector<cv::Point> pts;
      for (const auto& p : std::get<Polygon>(h.shape).points) pts.push_back(view.px(p.x, p.y));
      if (pts.size() >= 3) cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{pts}, kHazard, cv::LINE_AA);
    }
  }
  cv::addWeighted(overlay, kHazardAlpha, img, 1 - kHazardAlpha, 0, img);
  for (const auto& h : scene.hazards) {
    cv::Point at;
    if (const auto* c = std::get_if<Circle>(&h.shape))
      at = view.px(c->x, c->y);
    else if (!std::get<Polygon>(h.shape).points.empty())
      at = view.px(std::get<Polygon>(h.shape).points[0].x, std::get<Polygon>(h.shape).points[0].y);
    text.put(img, h.id, at + cv::Point(4, -4), kSmallText, kHazardText, false);
  }

  std::map<std::string, const SceneNode*> by_name;
  for (const auto& n : scene.nodes) by_name[n.name] = &n;
  bool any_edge = false;
  for (const auto& e : scene.edges) {
    auto a = by_name.find(e.a), b = by_name.find(e.b);
    if (a == by_name.end() || b == by_name.end()) continue;
    cv::line(img, view.px(a->second->x, a->second->y), view.px(b->second->x, b->second->y), kEdge, 1, cv::LINE_AA);
    any_edge = true;
  }
  bool any_path = false;
  for (const auto& s : scene.segments) {
    for (std::size_t i = 1; i < s.poses.size(); ++i)
      cv::line(img, view.px(s.poses[i - 1].x, s.poses[i - 1].y), view.px(s.poses[i].x, s.poses[i].y), kPath, 2,
               cv::LINE_AA);
    for (const auto& p : s.poses) cv::circle(img, view.px(p.x, p.y), 2, kPath, cv::FILLED, cv::LINE_AA);
    any_path = any_path || !s.poses.empty();
  }
  bool door_open = false, door_closed = false, door_unknown = false, any_room = false, any_other = false;
  for (const auto& n : scene.nodes) {
    const cv::Point p = view.px(n.x, n.y);
    if (n.kind == SceneNode::Kind::Door) {
      const bool closed = n.door_state == "closed", unknown = n.door_state == "unknown";
      (closed ? door_closed : unknown ? door_unknown : door_open) = true;
      const cv::Scalar col = closed ? kClosed : unknown ? kUnknownDoor : kOpen;
      cv::rectangle(img, p - cv::Point(5, 5), p + cv::Point(5, 5), col, cv::FILLED);
      cv::rectangle(img, p - cv::Point(5, 5), p + cv::Point(5, 5), kText, 1);
    } else if (n.kind == SceneNode::Kind::Room) {
      cv::circle(img, p, 4, kText, cv::FILLED, cv::LINE_AA);
      any_room = true;
    } else {
      cv::circle(img, p, 3, kNode, cv::FILLED, cv::LINE_AA);
      any_other = true;
    }
  }
  // Start and goal of the route: the first pose of the first segment with
  // poses, the last of the last.
  auto marker = [&](cv::Mat& on, cv::Point p, const cv::Scalar& colour, const char* letter, int radius) {
    cv::circle(on, p, radius, kWhite, cv::FILLED, cv::LINE_AA);
    cv::circle(on, p, radius - 1, colour, cv::FILLED, cv::LINE_AA);
    const cv::Size sz = text.size(letter, kSmallText);
    text.put(on, letter, p + cv::Point(-sz.width / 2, sz.height / 2), kSmallText, kWhite, false);
  };
  const Segment* first = nullptr;
  const Segment* last = nullptr;
  for (const auto& s : scene.segments)
    if (!s.poses.empty()) {
      if (!first) first = &s;
      last = &s;
    }
  if (first) {
    marker(img, view.px(first->poses.front().x, first->poses.front().y), kStart, "S", 8);
    marker(img, view.px(last->poses.back().x, last->poses.back().y), kGoal, "G", 8);
  }
  for (const auto& n : scene.nodes) {
    if (n.kind != SceneNode::Kind::Door) continue;
    text.put(img, n.name, view.px(n.x, n.y) + cv::Point(7, 12), kSmallText, kDoorText);
  }
  for (const auto& n : scene.nodes) {
    if (n.kind != SceneNode::Kind::Room) continue;
    text.put(img, n.name, view.px(n.x, n.y) + cv::Point(6, -6), kRoomText, kText);
  }
  pic.map_area = cv::Rect(0, 0, img.cols, img.rows);
  if (!options.key) {
    pic.image = img;
    return pic;
  }

  // The key: what this picture uses, in reading order.
  using Mark = LegendEntry::Mark;
  auto entry = [&](bool used, std::string label, Mark mark, cv::Scalar colour) {
    if (used) pic.legend.push_back({std::move(label), mark, colour, {}});
  };
  entry(any_free, "free floor", Mark::Area, kFree);
  entry(any_occupied, "wall / obstacle", Mark::Area, kOccupied);
  entry(any_unknown, "unknown", Mark::Area, kUnknown);
  entry(any_tint, "room found (one tint each)", Mark::Area, cv::Scalar(pastel(1)[0], pastel(1)[1], pastel(1)[2]));
  // As the map shows it: blended over the white floor.
  entry(!scene.hazards.empty(), "hazard", Mark::Area, kHazard * kHazardAlpha + kFree * (1 - kHazardAlpha));
  entry(any_edge, "connection", Mark::Line, kEdge);
  entry(door_open, "door open", Mark::Square, kOpen);
  entry(door_closed, "door closed", Mark::Square, kClosed);
  entry(door_unknown, "door unknown", Mark::Square, kUnknownDoor);
  entry(any_room, "room", Mark::Dot, kText);
  entry(any_other, "other node", Mark::Dot, kNode);
  entry(any_path, "path", Mark::Line, kPath);
  entry(first != nullptr, "start", Mark::Start, kStart);
  entry(first != nullptr, "goal", Mark::Goal, kGoal);

  constexpr int kPad = 8, kRow = 20, kSampleW = 18, kSampleH = 12, kGap = 16;
  const int width = std::max(img.cols, 360);
  // Lay the entries out in rows, then the scale bar and north arrow row.
  int x = kPad, y = kPad;
  for (auto& e : pic.legend) {
    const int w = kSampleW + 5 + text.size(e.label, kKeyText).width;
    if (x > kPad && x + w > width - kPad) x = kPad, y += kRow;
    e.sample = cv::Rect(x, y + (kRow - kSampleH) / 2 - 2, kSampleW, kSampleH);
    x += w + kGap;
  }
  const int bar_row = (pic.legend.empty() ? y : y + kRow) + 4;
  const double north = scene.north ? *scene.north : map.metadata().north.value_or(NAN);
  const bool has_north = std::isfinite(north);
  constexpr int kNorthBox = 44;
  const int panel_h = bar_row + std::max(kRow + 8, has_north ? kNorthBox : 0) + kPad;

  cv::Mat out(img.rows + panel_h, width, CV_8UC3, kPanel);
  img.copyTo(out(pic.map_area));
  pic.key_area = cv::Rect(0, img.rows, width, panel_h);
  cv::line(out, {0, img.rows}, {width - 1, img.rows}, cv::Scalar(150, 150, 150), 1);
  cv::Mat key = out(pic.key_area);
  for (auto& e : pic.legend) {
    const cv::Rect& r = e.sample;
    const cv::Point mid(r.x + r.width / 2, r.y + r.height / 2);
    switch (e.mark) {
      case Mark::Area:
        cv::rectangle(key, r, e.colour, cv::FILLED);
        cv::rectangle(key, r, cv::Scalar(120, 120, 120), 1);
        break;
      case Mark::Line:
        // Not antialiased: a horizontal sample is exact in its colour.
        cv::line(key, {r.x, mid.y}, {r.x + r.width - 1, mid.y}, e.colour, e.label == "path" ? 2 : 1, cv::LINE_8);
        break;
      case Mark::Square:
        cv::rectangle(key, mid - cv::Point(5, 5), mid + cv::Point(5, 5), e.colour, cv::FILLED);
        cv::rectangle(key, mid - cv::Point(5, 5), mid + cv::Point(5, 5), kText, 1);
        break;
      case Mark::Dot:
        cv::circle(key, mid, e.label == "room" ? 4 : 3, e.colour, cv::FILLED, cv::LINE_AA);
        break;
      case Mark::Start:
        marker(key, mid, kStart, "S", 8);
        break;
      case Mark::Goal:
        marker(key, mid, kGoal, "G", 8);
        break;
    }
    text.put(key, e.label, {r.x + r.width + 5, r.y + r.height - 1}, kKeyText, kText, false);
    e.sample += pic.key_area.tl();
  }

  // Scale bar: a round length of at most a third of the width (and 240 px).
  pic.scale_bar_m = round_length(px_per_m, std::min(240.0, width / 3.0));
  const int bar_px = static_cast<int>(std::lround(pic.scale_bar_m * px_per_m));
  const cv::Rect bar(kPad, bar_row + 10, bar_px, 4);
  cv::rectangle(key, bar, kBar, cv::FILLED);
  cv::line(key, {bar.x, bar.y - 4}, {bar.x, bar.y + bar.height + 3}, kBar, 1);
  cv::line(key, {bar.x + bar.width - 1, bar.y - 4}, {bar.x + bar.width - 1, bar.y + bar.height + 3}, kBar, 1);
  text.put(key, metres(pic.scale_bar_m), {bar.x + bar.width + 6, bar.y + 6}, kKeyText, kText, false);
  pic.scale_bar = bar + pic.key_area.tl();

  if (has_north) {
    // North's direction on the image, through the map's own transform (its
    // origin yaw turns the map frame against the image).
    const cv::Point2d a = map.world_to_image(0, 0), b = map.world_to_image(std::cos(north), std::sin(north));
    cv::Point2d d = b - a;
    d /= std::max(1e-9, std::hypot(d.x, d.y));
    const cv::Point c(width - kPad - kNorthBox / 2, bar_row + kNorthBox / 2 - 2);
    const cv::Point tail = c - cv::Point(static_cast<int>(std::lround(d.x * 14)), static_cast<int>(std::lround(d.y * 14)));
    const cv::Point tip = c + cv::Point(static_cast<int>(std::lround(d.x * 14)), static_cast<int>(std::lround(d.y * 14)));
    cv::circle(key, c, kNorthBox / 2 - 1, cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
    cv::arrowedLine(key, tail, tip, kNorth, 2, cv::LINE_AA, 0, 0.35);
    const cv::Size sz = text.size("N", kKeyText);
    text.put(key, "N", {c.x - kNorthBox / 2 - sz.width - 4, c.y + sz.height / 2}, kKeyText, kNorth, false);
    pic.north_from = tail + pic.key_area.tl();
    pic.north_to = tip + pic.key_area.tl();
  }
  pic.image = out;
  return pic;
}

cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options, std::ostream& warnings) {
  Picture p = draw(map, scene, options);
  for (const auto& w : p.warnings) warnings << "hestia: warning: " << w << "\n";
  return p.image;
}

cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options) {
  return render(map, scene, options, std::cerr);
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw MapError(file, std::string("cannot write the PNG: ") + e.what());
  }
  if (!ok) throw MapError(file, "cannot write the PNG: check that the folder exists and is writable");
}

}  // namespace hestia::navigation
