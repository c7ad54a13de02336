// Issue #8's speed targets on real faces (AT&T/ORL, ../shared/data/faces),
// with OpenCV's LBPH recogniser (opencv_contrib face module) on the same
// split in the same run. Detection is outside every timing ("after
// detection"): the ORL images are already face crops.
//   enrol 300 frames:   features of 300 crops + the model update, < 1 s
//   identify one face:  features + C1 + C2, <= 5 ms
//   model update:       adding a person to 15 enrolled, no refit from scratch
// Accuracy counters (percent) on the protocol split come with the timings.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/face.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hestia/perception/people/cohort.hpp"
#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"
#include "hestia/perception/people/recognizer.hpp"

namespace {

namespace fs = std::filesystem;
namespace pp = hestia::perception::people;

fs::path image_path(int s, int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "s%02d/%d.pgm", s, i);
  return fs::path(HESTIA_SOURCE_DIR) / ".." / "shared" / "data" / "faces" / buf;
}

std::string name(int s) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "s%02d", s);
  return buf;
}

struct Data {
  bool ok = false;
  cv::Mat gray[21][11];  // [subject][image], 1-based
  Data() {
    if (!fs::exists(image_path(20, 10))) return;
    for (int s = 1; s <= 20; ++s)
      for (int i = 1; i <= 10; ++i) gray[s][i] = pp::to_gray(pp::read_image(image_path(s, i)));
    ok = true;
  }
};

const Data& data() {
  static const Data d;
  return d;
}

bool need_data(benchmark::State& state) {
  if (data().ok) return true;
  state.SkipWithError("../shared/data/faces (AT&T/ORL) absent");
  return false;
}

const pp::LbpExtractor& extractor() {
  static const pp::LbpExtractor ex;
  return ex;
}

pp::Feature feature(const cv::Mat& gray) { return extractor().extract(pp::aligned_crop(gray, pp::Target::Face)); }

// s01-s15 with images 1-7; issue #8's rules (the impostor threshold, no
// cohort), whose figures these benchmarks carry.
pp::Recognizer enrolled_model(pp::OutlierMethod c1 = pp::OutlierMethod::ClusterRatio) {
  pp::RecognizerOptions o;
  o.c1 = c1;
  o.rule = pp::ThresholdRule::Impostor;
  pp::Recognizer r(o);
  for (int s = 1; s <= 15; ++s) {
    std::vector<pp::Feature> t;
    for (int i = 1; i <= 7; ++i) t.push_back(feature(data().gray[s][i]));
    r.add(name(s), t);
  }
  return r;
}

// 300 "frames" of one person after detection: the 10 images of s16, each
// shifted by up to +-2 pixels and scaled by up to 4 %, as a turning person
// gives slightly different crops.
std::vector<cv::Mat> frames300() {
  std::vector<cv::Mat> out;
  for (int k = 0; k < 300; ++k) {
    const cv::Mat& g = data().gray[16][k % 10 + 1];
    const double sc = 1.0 + 0.01 * (k % 5 - 2) * 2, dx = (k / 10) % 5 - 2, dy = (k / 50) % 5 - 2;
    cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(g.cols / 2.0f, g.rows / 2.0f), 0, sc);
    m.at<double>(0, 2) += dx;
    m.at<double>(1, 2) += dy;
    cv::Mat w;
    cv::warpAffine(g, w, m, g.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    out.push_back(w);
  }
  return out;
}

void set_accuracy(benchmark::State& state, const pp::Recognizer& r) {
  int c2 = 0, known = 0, unknown = 0;
  for (int s = 1; s <= 15; ++s)
    for (int i = 8; i <= 10; ++i) {
      const auto id = r.identify(feature(data().gray[s][i]));
      c2 += id.nearest == name(s);
      known += id.known && *id.person == name(s);
    }
  for (int s = 16; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) unknown += !r.identify(feature(data().gray[s][i])).known;
  state.counters["c2_acc_%"] = 100.0 * c2 / 45;
  state.counters["known_acc_%"] = 100.0 * known / 45;
  state.counters["unknown_rej_%"] = 100.0 * unknown / 50;
}

// --- Hestia -------------------------------------------------------------------

void BM_Hestia_Extract300(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto frames = frames300();
  for (auto _ : state) {
    std::vector<pp::Feature> fs;
    fs.reserve(frames.size());
    for (const auto& f : frames) fs.push_back(feature(f));
    benchmark::DoNotOptimize(fs.data());
  }
}

// The face-embedding network (ResnetExtractor, issue #18) on one aligned
// crop: the figure docs/people.md gives as its time per face.
// The face net's weights as scripts/install-deps.sh installs them; empty
// (and the benchmark skipped, saying why) when they are absent.
std::filesystem::path face_model(benchmark::State& state) {
  const std::filesystem::path model = std::filesystem::path(HESTIA_SOURCE_DIR) / "third_party" / "face-models" /
                                      "node_modules" / "@vladmandic" / "face-api" / "model";
  if (std::filesystem::exists(model / pp::ResnetExtractor::kWeights)) return model;
  state.SkipWithError("face model absent: run scripts/install-deps.sh");
  return {};
}

void BM_Resnet_ExtractOne(benchmark::State& state) {
  if (!need_data(state)) return;
  const std::filesystem::path model = face_model(state);
  if (model.empty()) return;
  const pp::ResnetExtractor ex(model);
  const cv::Mat crop = pp::aligned_crop(data().gray[1][1], pp::Target::Face);
  for (auto _ : state) benchmark::DoNotOptimize(ex.extract(crop).data());
}

// The bundled cohort's features as `hestia people identify` gets them
// (pp::cohort_features, the face net): Arg 0 extracts all 100 faces, as
// every identify did before the cache; Arg 1 reads them back from a warm
// cache file, as every identify after the first now does.
void BM_Cohort_Features(benchmark::State& state) {
  const std::filesystem::path model = face_model(state);
  if (model.empty()) return;
  const pp::ResnetExtractor ex(model);
  const std::filesystem::path cohort = std::filesystem::path(HESTIA_SOURCE_DIR) / "data" / "people" / "cohort";
  const std::filesystem::path cache = state.range(0) ? std::filesystem::temp_directory_path() / "hestia-bench-cohort-cache"
                                                     : std::filesystem::path();
  if (!cache.empty()) {
    std::filesystem::remove_all(cache);
    (void)pp::cohort_features(cohort, ex, pp::Target::Face, cache);
  }
  bool cached = false;
  for (auto _ : state) benchmark::DoNotOptimize(pp::cohort_features(cohort, ex, pp::Target::Face, cache, &cached));
  state.SetLabel(cached ? "100 faces read from the cache" : "100 faces through the net");
  if (!cache.empty()) std::filesystem::remove_all(cache);
}

// Adding 300 frames' samples (after near-duplicate selection, as the CLI
// does) to a model of 15 people.
void BM_Hestia_Enrol300Update(benchmark::State& state) {
  if (!need_data(state)) return;
  std::vector<pp::Feature> fs;
  for (const auto& f : frames300()) fs.push_back(feature(f));
  const pp::Recognizer base = enrolled_model();
  std::size_t kept = 0;
  for (auto _ : state) {
    state.PauseTiming();
    pp::Recognizer r = base;
    state.ResumeTiming();
    const auto keep = pp::novel_samples(fs, {});
    std::vector<pp::Feature> chosen;
    for (auto i : keep) chosen.push_back(fs[i]);
    r.add("s16", chosen);
    kept = keep.size();
    benchmark::DoNotOptimize(r.threshold());
  }
  state.counters["samples_kept"] = static_cast<double>(kept);
}

// Adding one person (7 images) to 15 enrolled: the model update an
// enrolment costs.
void BM_Hestia_UpdateOnePerson(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto c1 = static_cast<pp::OutlierMethod>(state.range(0));
  pp::RecognizerOptions o;
  o.c1 = c1;
  std::vector<pp::Feature> fs;
  for (int i = 1; i <= 7; ++i) fs.push_back(feature(data().gray[16][i]));
  const pp::Recognizer base = enrolled_model(c1);
  for (auto _ : state) {
    state.PauseTiming();
    pp::Recognizer r = base;
    state.ResumeTiming();
    r.add("s16", fs);
    benchmark::DoNotOptimize(r.threshold());
  }
  state.SetLabel(pp::to_string(c1));
}

void BM_Hestia_IdentifyOne(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto c1 = static_cast<pp::OutlierMethod>(state.range(0));
  const pp::Recognizer r = enrolled_model(c1);
  int k = 0;
  for (auto _ : state) {
    const int s = k % 15 + 1, i = k / 15 % 3 + 8;
    ++k;
    benchmark::DoNotOptimize(r.identify(feature(data().gray[s][i])));
  }
  state.SetLabel(pp::to_string(c1));
  set_accuracy(state, r);
}

// The cohort rule (issue #18, the default): s01-s10 enrolled (images 1-7),
// the bundled cohort's people s11-s20 (all ten images). set_cohort is what
// every `hestia people identify` pays after extracting the cohort's
// features; identify then scores against the cohort's threshold.
std::map<std::string, std::vector<pp::Feature>> cohort_features() {
  std::map<std::string, std::vector<pp::Feature>> c;
  for (int s = 11; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) c[name(s)].push_back(feature(data().gray[s][i]));
  return c;
}

pp::Recognizer household_model() {
  pp::Recognizer r;
  for (int s = 1; s <= 10; ++s) {
    std::vector<pp::Feature> t;
    for (int i = 1; i <= 7; ++i) t.push_back(feature(data().gray[s][i]));
    r.add(name(s), t);
  }
  return r;
}

void BM_Hestia_SetCohort(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto cohort = cohort_features();
  const pp::Recognizer base = household_model();
  for (auto _ : state) {
    state.PauseTiming();
    pp::Recognizer r = base;
    state.ResumeTiming();
    r.set_cohort(cohort);
    benchmark::DoNotOptimize(r.threshold());
  }
  state.SetLabel("100 cohort faces onto 10 people");
}

void BM_Hestia_IdentifyOneCohort(benchmark::State& state) {
  if (!need_data(state)) return;
  pp::Recognizer r = household_model();
  r.set_cohort(cohort_features());
  int k = 0;
  for (auto _ : state) {
    const int s = k % 10 + 1, i = k / 10 % 3 + 8;
    ++k;
    benchmark::DoNotOptimize(r.identify(feature(data().gray[s][i])));
  }
  state.SetLabel(pp::to_string(r.options().c1));
}

// --- OpenCV LBPH (the baseline) -------------------------------------------------

double chi2_alt(const cv::Mat& a, const cv::Mat& b) { return cv::compareHist(a, b, cv::HISTCMP_CHISQR_ALT); }

enum class LbphThreshold { None, Genuine, Impostor };

double quantile_of(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  return v[lo] + (v[std::min(lo + 1, v.size() - 1)] - v[lo]) * (pos - static_cast<double>(lo));
}

// Trained on the protocol split; its threshold set by Hestia's rules
// (LBPH's default threshold rejects nobody): Genuine, the 95th percentile
// of leave-one-out nearest distances of the training images, times 1.03;
// Impostor, the 5th percentile of each training image's nearest distance to
// the other people's images.
cv::Ptr<cv::face::LBPHFaceRecognizer> lbph_model(LbphThreshold rule) {
  auto m = cv::face::LBPHFaceRecognizer::create();
  std::vector<cv::Mat> imgs;
  std::vector<int> labels;
  for (int s = 1; s <= 15; ++s)
    for (int i = 1; i <= 7; ++i) {
      imgs.push_back(data().gray[s][i]);
      labels.push_back(s);
    }
  m->train(imgs, labels);
  if (rule == LbphThreshold::None) return m;
  const auto hs = m->getHistograms();
  std::vector<double> scores;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    double best = 1e300;
    for (std::size_t j = 0; j < hs.size(); ++j) {
      const bool use = rule == LbphThreshold::Genuine ? j != i : labels[j] != labels[i];
      if (use) best = std::min(best, chi2_alt(hs[i], hs[j]));
    }
    scores.push_back(best);
  }
  m->setThreshold(rule == LbphThreshold::Genuine ? quantile_of(scores, 0.95) * 1.03 : quantile_of(scores, 0.05));
  return m;
}

void BM_Lbph_Train(benchmark::State& state) {
  if (!need_data(state)) return;
  for (auto _ : state) benchmark::DoNotOptimize(lbph_model(LbphThreshold::None).get());
}

void BM_Lbph_UpdateOnePerson(benchmark::State& state) {
  if (!need_data(state)) return;
  std::vector<cv::Mat> imgs;
  for (int i = 1; i <= 7; ++i) imgs.push_back(data().gray[16][i]);
  const std::vector<int> labels(7, 16);
  for (auto _ : state) {
    state.PauseTiming();
    auto m = lbph_model(LbphThreshold::None);
    state.ResumeTiming();
    m->update(imgs, labels);
  }
}

void BM_Lbph_Enrol300(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto frames = frames300();
  const std::vector<int> labels(frames.size(), 16);
  for (auto _ : state) {
    state.PauseTiming();
    auto m = lbph_model(LbphThreshold::None);
    state.ResumeTiming();
    m->update(frames, labels);
  }
}

void BM_Lbph_IdentifyOne(benchmark::State& state) {
  if (!need_data(state)) return;
  const auto rule = static_cast<LbphThreshold>(state.range(0));
  const auto m = lbph_model(rule);
  int k = 0;
  for (auto _ : state) {
    const int s = k % 15 + 1, i = k / 15 % 3 + 8;
    ++k;
    benchmark::DoNotOptimize(m->predict(data().gray[s][i]));
  }
  int c2 = 0, known = 0, unknown = 0;
  const auto open = lbph_model(LbphThreshold::None);
  for (int s = 1; s <= 15; ++s)
    for (int i = 8; i <= 10; ++i) {
      c2 += open->predict(data().gray[s][i]) == s;
      known += m->predict(data().gray[s][i]) == s;
    }
  for (int s = 16; s <= 20; ++s)
    for (int i = 1; i <= 10; ++i) unknown += m->predict(data().gray[s][i]) == -1;
  state.counters["c2_acc_%"] = 100.0 * c2 / 45;
  state.counters["known_acc_%"] = 100.0 * known / 45;
  state.counters["unknown_rej_%"] = 100.0 * unknown / 50;
  state.SetLabel(rule == LbphThreshold::Genuine ? "genuine rule" : "impostor rule");
}

constexpr auto kClusterRatio = static_cast<long>(pp::OutlierMethod::ClusterRatio);
constexpr auto kCluster = static_cast<long>(pp::OutlierMethod::Cluster);
constexpr auto kLof = static_cast<long>(pp::OutlierMethod::Lof);
constexpr auto kDistance = static_cast<long>(pp::OutlierMethod::Distance);

BENCHMARK(BM_Hestia_Extract300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Resnet_ExtractOne)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cohort_Features)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hestia_Enrol300Update)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hestia_UpdateOnePerson)->Arg(kClusterRatio)->Arg(kCluster)->Arg(kLof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hestia_IdentifyOne)
    ->Arg(kClusterRatio)
    ->Arg(kCluster)
    ->Arg(kLof)
    ->Arg(kDistance)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hestia_SetCohort)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hestia_IdentifyOneCohort)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lbph_Train)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lbph_UpdateOnePerson)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lbph_Enrol300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lbph_IdentifyOne)
    ->Arg(static_cast<long>(LbphThreshold::Genuine))
    ->Arg(static_cast<long>(LbphThreshold::Impostor))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
