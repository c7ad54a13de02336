#include "hestia/perception/people/cohort.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <system_error>
#include <utility>

namespace hestia::perception::people {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[4] = {'H', 'C', 'C', '1'};
// A bundled cohort is 100 faces of 128 floats (51 KB); this only stops a
// stray huge file from being read into memory.
constexpr std::uintmax_t kMaxCacheBytes = 64u << 20;

struct Image {
  fs::path file;
  std::string person, relative;
  std::uintmax_t size = 0;
  std::int64_t mtime_ns = 0;
};

std::vector<Image> list_images(const fs::path& dir) {
  std::vector<Image> out;
  std::error_code ec;
  std::vector<fs::path> people;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) people.push_back(e.path());
  std::sort(people.begin(), people.end());
  for (const fs::path& person : people) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(person, ec))
      if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      Image im;
      im.file = f;
      im.person = person.filename().string();
      im.relative = im.person + "/" + f.filename().string();
      im.size = fs::file_size(f, ec);
      const auto t = fs::last_write_time(f, ec);
      im.mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
      out.push_back(std::move(im));
    }
  }
  return out;
}

std::string cache_key(const fs::path& dir, const FeatureExtractor& ex, Target target, const FaceDetector* through,
                      const std::vector<Image>& images) {
  std::error_code ec;
  fs::path where = fs::canonical(dir, ec);
  if (ec) where = fs::absolute(dir).lexically_normal();
  std::string key = "hestia cohort cache 1\n" + ex.id() + "\n" + std::to_string(static_cast<int>(target)) + "\n" +
                    (through ? "detected by " + through->id() : std::string("aligned")) + "\n" + where.string() + "\n";
  for (const Image& im : images)
    key += im.relative + "\t" + std::to_string(im.size) + "\t" + std::to_string(im.mtime_ns) + "\n";
  return key;
}

std::string hex_fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

std::string encode(const std::string& key, const CohortFeatures& c) {
  std::string out(kMagic, sizeof kMagic);
  put_u64(out, key.size());
  out += key;
  put_u64(out, c.size());
  for (const auto& [name, feats] : c) {
    put_u64(out, name.size());
    out += name;
    put_u64(out, feats.size());
    put_u64(out, feats.empty() ? 0 : feats.front().size());
    for (const Feature& f : feats) out.append(reinterpret_cast<const char*>(f.data()), f.size() * sizeof(float));
  }
  return out;
}

// Bounds-checked reading of encode()'s layout: nullopt for anything else.
class Reader {
 public:
  explicit Reader(const std::string& b) : b_(b) {}
  bool u64(std::uint64_t& v) {
    if (b_.size() - at_ < sizeof v) return false;
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  bool bytes(std::uint64_t n, std::string& out) {
    if (b_.size() - at_ < n) return false;
    out.assign(b_, at_, n);
    at_ += n;
    return true;
  }
  bool floats(std::uint64_t n, Feature& out) {
    if (n > (b_.size() - at_) / sizeof(float)) return false;
    out.resize(n);
    std::memcpy(out.data(), b_.data() + at_, n * sizeof(float));
    at_ += n * sizeof(float);
    return true;
  }
  bool skip(std::size_t n) {
    if (b_.size() - at_ < n) return false;
    at_ += n;
    return true;
  }
  bool done() const { return at_ == b_.size(); }

 private:
  const std::string& b_;
  std::size_t at_ = 0;
};

std::optional<CohortFeatures> decode(const std::string& bytes, const std::string& key, int dims) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
  Reader r(bytes);
  r.skip(sizeof kMagic);
  std::uint64_t n = 0, people = 0;
  std::string stored;
  if (!r.u64(n) || !r.bytes(n, stored) || stored != key || !r.u64(people)) return std::nullopt;
  CohortFeatures c;
  for (std::uint64_t p = 0; p < people; ++p) {
    std::string name;
    std::uint64_t count = 0, d = 0;
    if (!r.u64(n) || !r.bytes(n, name) || !r.u64(count) || !r.u64(d)) return std::nullopt;
    if (d != static_cast<std::uint64_t>(dims) || count > bytes.size()) return std::nullopt;
    auto& feats = c[name];
    feats.resize(count);
    for (Feature& f : feats)
      if (!r.floats(d, f)) return std::nullopt;
  }
  if (!r.done()) return std::nullopt;
  return c;
}

std::optional<std::string> read_file(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec || size > kMaxCacheBytes) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return b;
}

// Keeps the newest kMaxCacheFiles cohort caches in `dir`.
void prune(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> caches;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.rfind("cohort-", 0) == 0 && e.path().extension() == ".bin")
      caches.emplace_back(e.last_write_time(ec), e.path());
  }
  if (caches.size() <= kMaxCacheFiles) return;
  std::sort(caches.begin(), caches.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = kMaxCacheFiles; i < caches.size(); ++i) fs::remove(caches[i].second, ec);
}

void write_cache(const fs::path& dir, const fs::path& file, const std::string& bytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::random_device rd;
  const fs::path tmp = file.string() + ".tmp" + std::to_string(rd());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
  prune(dir);
}

}  // namespace

CohortFeatures cohort_features(const fs::path& dir, const FeatureExtractor& extractor, Target target,
                               const fs::path& cache_dir, bool* from_cache, const FaceDetector* through) {
  if (through && target != Target::Face) throw PeopleError("a cohort is cut by a face detector only for faces");
  if (from_cache) *from_cache = false;
  const std::vector<Image> images = list_images(dir);
  std::string key;
  fs::path file;
  if (!cache_dir.empty()) {
    key = cache_key(dir, extractor, target, through, images);
    file = cache_dir / ("cohort-" + hex_fnv1a(key) + ".bin");
    if (const auto bytes = read_file(file))
      if (auto c = decode(*bytes, key, extractor.dims())) {
        if (from_cache) *from_cache = true;
        return std::move(*c);
      }
  }
  CohortFeatures c;
  for (const Image& im : images) {
    const cv::Mat photo = read_image(im.file);
    c[im.person].push_back(extractor.extract(through ? photo_as_detected(photo, *through) : aligned_crop(photo, target)));
  }
  if (!cache_dir.empty()) write_cache(cache_dir, file, encode(key, c));
  return c;
}

}  // namespace hestia::perception::people
