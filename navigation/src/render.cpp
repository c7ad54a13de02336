#include "hestia/navigation/render.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hestia::navigation {

namespace {

const cv::Scalar kFree(255, 255, 255), kOccupied(0, 0, 0), kUnknown(205, 205, 205);
const cv::Scalar kEdge(200, 120, 40), kNode(200, 120, 40), kOpen(40, 170, 40), kClosed(30, 30, 220),
    kUnknownDoor(0, 170, 240), kHazard(0, 140, 255), kPath(200, 0, 200), kText(20, 20, 20), kDoorText(20, 20, 140);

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

cv::Mat render(const OccupancyMap& map, const Scene& scene, const RenderOptions& options) {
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
  cv::Mat base(roi.height, roi.width, CV_8UC3);
  for (int r = 0; r < roi.height; ++r)
    for (int c = 0; c < roi.width; ++c) {
      const std::int8_t v = map.value({r + roi.y, c + roi.x});
      cv::Scalar col = v == 0 ? kFree : v == 100 ? kOccupied : v == -1 ? kUnknown : cv::Scalar(255 - 2.5 * v, 255 - 2.5 * v, 255 - 2.5 * v);
      base.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(col[0]), static_cast<uchar>(col[1]), static_cast<uchar>(col[2]));
      if (tint && v == 0)
        if (const int l = scene.room_labels.at<int>(r + roi.y, c + roi.x); l > 0) base.at<cv::Vec3b>(r, c) = pastel(l);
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
  cv::addWeighted(overlay, 0.45, img, 0.55, 0, img);
  for (const auto& h : scene.hazards) {
    cv::Point at;
    if (const auto* c = std::get_if<Circle>(&h.shape))
      at = view.px(c->x, c->y);
    else if (!std::get<Polygon>(h.shape).points.empty())
      at = view.px(std::get<Polygon>(h.shape).points[0].x, std::get<Polygon>(h.shape).points[0].y);
    cv::putText(img, h.id, at + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 90, 200), 1,
                cv::LINE_AA);
  }

  std::map<std::string, const SceneNode*> by_name;
  for (const auto& n : scene.nodes) by_name[n.name] = &n;
  for (const auto& e : scene.edges) {
    auto a = by_name.find(e.a), b = by_name.find(e.b);
    if (a == by_name.end() || b == by_name.end()) continue;
    cv::line(img, view.px(a->second->x, a->second->y), view.px(b->second->x, b->second->y), kEdge, 1, cv::LINE_AA);
  }
  for (const auto& s : scene.segments) {
    for (std::size_t i = 1; i < s.poses.size(); ++i)
      cv::line(img, view.px(s.poses[i - 1].x, s.poses[i - 1].y), view.px(s.poses[i].x, s.poses[i].y), kPath, 2,
               cv::LINE_AA);
    for (const auto& p : s.poses) cv::circle(img, view.px(p.x, p.y), 2, kPath, cv::FILLED, cv::LINE_AA);
  }
  for (const auto& n : scene.nodes) {
    const cv::Point p = view.px(n.x, n.y);
    if (n.kind == SceneNode::Kind::Door) {
      const cv::Scalar col = n.door_state == "closed" ? kClosed : n.door_state == "unknown" ? kUnknownDoor : kOpen;
      cv::rectangle(img, p - cv::Point(5, 5), p + cv::Point(5, 5), col, cv::FILLED);
      cv::rectangle(img, p - cv::Point(5, 5), p + cv::Point(5, 5), kText, 1);
    } else if (n.kind == SceneNode::Kind::Room) {
      cv::circle(img, p, 4, kText, cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(img, p, 3, kNode, cv::FILLED, cv::LINE_AA);
    }
  }
  for (const auto& n : scene.nodes) {
    if (n.kind != SceneNode::Kind::Door) continue;
    const cv::Point p = view.px(n.x, n.y) + cv::Point(7, 12);
    cv::putText(img, n.name, p, cv::FONT_HERSHEY_SIMPLEX, 0.32, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::putText(img, n.name, p, cv::FONT_HERSHEY_SIMPLEX, 0.32, kDoorText, 1, cv::LINE_AA);
  }
  for (const auto& n : scene.nodes) {
    if (n.kind != SceneNode::Kind::Room) continue;
    const cv::Point p = view.px(n.x, n.y) + cv::Point(6, -6);
    cv::putText(img, n.name, p, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
    cv::putText(img, n.name, p, cv::FONT_HERSHEY_SIMPLEX, 0.45, kText, 1, cv::LINE_AA);
  }
  return img;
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
