#include "hestia/perception/people/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hestia::perception::people {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMinSamples = 3;
constexpr double kTooFewSamples = -1.0;  // threshold_: fewer than kMinSamples in all
constexpr double kNoCohort = -2.0;       // threshold_: the cohort rule without a cohort

cv::Mat as_rows(const std::vector<Feature>& fs, int dims) {
  cv::Mat m(static_cast<int>(fs.size()), dims, CV_32F);
  for (std::size_t i = 0; i < fs.size(); ++i)
    std::copy(fs[i].begin(), fs[i].end(), m.ptr<float>(static_cast<int>(i)));
  return m;
}

// Rows minus `mean`, each scaled to unit length (a zero row stays zero).
cv::Mat centre_rows(const cv::Mat& rows, const cv::Mat& mean) {
  cv::Mat out(rows.rows, rows.cols, CV_32F);
  for (int i = 0; i < rows.rows; ++i) {
    cv::Mat r = out.row(i);
    cv::subtract(rows.row(i), mean, r);
    const double n = cv::norm(r);
    if (n > 0) r /= n;
  }
  return out;
}

cv::Mat squared_norms(const cv::Mat& rows) {
  cv::Mat n(rows.rows, 1, CV_32F);
  for (int i = 0; i < rows.rows; ++i) n.at<float>(i) = static_cast<float>(rows.row(i).dot(rows.row(i)));
  return n;
}

// Euclidean distances between the rows of a (with squared norms na) and b.
cv::Mat cross_distances(const cv::Mat& a, const cv::Mat& na, const cv::Mat& b, const cv::Mat& nb) {
  cv::Mat g;
  cv::gemm(a, b, -2.0, cv::noArray(), 0.0, g, cv::GEMM_2_T);
  for (int i = 0; i < g.rows; ++i) {
    float* r = g.ptr<float>(i);
    const float ni = na.at<float>(i);
    for (int j = 0; j < g.cols; ++j) r[j] = std::sqrt(std::max(0.0f, r[j] + ni + nb.at<float>(j)));
  }
  return g;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kInf;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

// k-means of the rows of pts into k clusters (k-means++ with a fixed seed,
// so the same samples give the same clusters); one cluster is the mean.
void cluster_rows(const cv::Mat& pts, int k, cv::Mat& labels, cv::Mat& centres) {
  if (k == 1) {
    cv::reduce(pts, centres, 0, cv::REDUCE_AVG);
    labels = cv::Mat::zeros(pts.rows, 1, CV_32S);
    return;
  }
  cv::theRNG().state = 0x5eed;
  cv::kmeans(pts, k, labels, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-4), 3,
             cv::KMEANS_PP_CENTERS, centres);
}

}  // namespace

const char* to_string(ThresholdRule r) {
  switch (r) {
    case ThresholdRule::Cohort: return "cohort";
    case ThresholdRule::Impostor: return "impostor";
    case ThresholdRule::Genuine: return "genuine";
  }
  return "?";
}

const char* to_string(CohortNorm n) {
  switch (n) {
    case CohortNorm::None: return "none";
    case CohortNorm::Ratio: return "ratio";
    case CohortNorm::TNorm: return "t-norm";
  }
  return "?";
}

const char* to_string(OutlierMethod m) {
  switch (m) {
    case OutlierMethod::Lof: return "lof";
    case OutlierMethod::Cluster: return "cluster";
    case OutlierMethod::ClusterRatio: return "cluster-ratio";
    case OutlierMethod::Distance: return "distance";
    case OutlierMethod::None: return "none";
  }
  return "?";
}

OutlierMethod outlier_method_from_string(const std::string& t) {
  for (auto m : {OutlierMethod::Lof, OutlierMethod::Cluster, OutlierMethod::ClusterRatio, OutlierMethod::Distance,
                 OutlierMethod::None})
    if (t == to_string(m)) return m;
  throw PeopleError("unknown outlier detector '" + t + "'; give cluster-ratio, cluster, lof, distance or none");
}

Recognizer::Recognizer(RecognizerOptions options) : opt_(options) {
  if (opt_.lof_k < 1) throw PeopleError("lof_k must be at least 1");
  if (opt_.cluster_size < 1) throw PeopleError("cluster_size must be at least 1");
  if (!(opt_.quantile >= 0 && opt_.quantile <= 1)) throw PeopleError("quantile must be in [0, 1]");
  if (!(opt_.far >= 0 && opt_.far <= 1)) throw PeopleError("far must be in [0, 1]");
  if (!(opt_.margin > 0)) throw PeopleError("margin must be positive");
}

void Recognizer::add(const std::string& person, const std::vector<Feature>& features) {
  if (person.empty()) throw PeopleError("a person's name is empty");
  if (features.empty()) return;
  const int dims = data_.empty() && cohort_.empty() ? static_cast<int>(features.front().size()) : this->dims();
  if (dims == 0) throw PeopleError("a feature is empty");
  for (const auto& f : features)
    if (static_cast<int>(f.size()) != dims)
      throw PeopleError("a feature has " + std::to_string(f.size()) + " values where " + std::to_string(dims) +
                        " were expected: every sample must come from the same extractor");
  auto [it, fresh] = label_.try_emplace(person, static_cast<int>(names_.size()));
  if (fresh) names_.push_back(person);
  const int label = it->second;

  const cv::Mat raw = as_rows(features, dims);
  const cv::Mat rows = in_space(raw);
  const cv::Mat nrows = squared_norms(rows);
  const int n = data_.rows, m = rows.rows;
  cv::Mat dist(n + m, n + m, CV_32F);
  if (n > 0) {
    dist_.copyTo(dist(cv::Rect(0, 0, n, n)));
    const cv::Mat cross = cross_distances(rows, nrows, data_, norms_);  // m x n
    cross.copyTo(dist(cv::Rect(0, n, n, m)));
    cv::Mat(cross.t()).copyTo(dist(cv::Rect(n, 0, m, n)));
  }
  cv::Mat self = cross_distances(rows, nrows, rows, nrows);
  for (int i = 0; i < m; ++i) self.at<float>(i, i) = 0.0f;
  self.copyTo(dist(cv::Rect(n, n, m, m)));
  dist_ = dist;
  if (n == 0) {
    data_ = rows.clone();
    norms_ = nrows.clone();
    raw_ = raw.clone();
  } else {
    cv::vconcat(data_, rows, data_);
    cv::vconcat(norms_, nrows, norms_);
    cv::vconcat(raw_, raw, raw_);
  }
  labels_.insert(labels_.end(), static_cast<std::size_t>(m), label);
  assign_.insert(assign_.end(), static_cast<std::size_t>(m), -1);
  dirty_.push_back(label);
  refit();
}

std::size_t Recognizer::remove(const std::string& person) {
  auto it = label_.find(person);
  if (it == label_.end()) return 0;
  const int label = it->second;
  std::vector<int> keep;
  for (int i = 0; i < data_.rows; ++i)
    if (labels_[static_cast<std::size_t>(i)] != label) keep.push_back(i);
  const std::size_t removed = static_cast<std::size_t>(data_.rows) - keep.size();
  const int k = static_cast<int>(keep.size());
  cv::Mat data(k, data_.cols, CV_32F), raw(k, data_.cols, CV_32F), norms(k, 1, CV_32F), dist(k, k, CV_32F);
  std::vector<int> labels, assign;
  for (int a = 0; a < k; ++a) {
    const int i = keep[static_cast<std::size_t>(a)];
    data_.row(i).copyTo(data.row(a));
    raw_.row(i).copyTo(raw.row(a));
    norms.at<float>(a) = norms_.at<float>(i);
    for (int b = 0; b < k; ++b) dist.at<float>(a, b) = dist_.at<float>(i, keep[static_cast<std::size_t>(b)]);
    const int l = labels_[static_cast<std::size_t>(i)];
    labels.push_back(l > label ? l - 1 : l);
  }
  // Drop the person's clusters and renumber the rest.
  std::vector<int> new_row(centre_label_.size(), -1);
  cv::Mat centres;
  std::vector<int> centre_label;
  for (std::size_t c = 0; c < centre_label_.size(); ++c) {
    const int l = centre_label_[c];
    if (l == label) continue;
    new_row[c] = static_cast<int>(centre_label.size());
    centres.push_back(centres_.row(static_cast<int>(c)));
    centre_label.push_back(l > label ? l - 1 : l);
  }
  for (int a = 0; a < k; ++a) {
    const int c = assign_[static_cast<std::size_t>(keep[static_cast<std::size_t>(a)])];
    assign.push_back(c >= 0 ? new_row[static_cast<std::size_t>(c)] : -1);
  }
  data_ = k ? data : cv::Mat();
  raw_ = k ? raw : cv::Mat();
  norms_ = norms;
  dist_ = dist;
  labels_ = std::move(labels);
  assign_ = std::move(assign);
  centres_ = centres;
  centre_label_ = std::move(centre_label);
  names_.erase(names_.begin() + label);
  label_.clear();
  for (std::size_t i = 0; i < names_.size(); ++i) label_[names_[i]] = static_cast<int>(i);
  for (int& d : dirty_) d = d > label ? d - 1 : (d == label ? -1 : d);
  std::erase(dirty_, -1);
  refit();
  return removed;
}

std::size_t Recognizer::samples(const std::string& person) const {
  auto it = label_.find(person);
  if (it == label_.end()) return 0;
  return static_cast<std::size_t>(std::count(labels_.begin(), labels_.end(), it->second));
}

std::vector<std::string> Recognizer::people() const {
  std::vector<std::string> v = names_;
  std::sort(v.begin(), v.end());
  return v;
}

void Recognizer::recluster(int label) {
  // Remove the label's old clusters (their rows), then cluster its samples.
  std::vector<int> idx;
  for (int i = 0; i < data_.rows; ++i)
    if (labels_[static_cast<std::size_t>(i)] == label) idx.push_back(i);
  {
    std::vector<int> new_row(centre_label_.size(), -1);
    cv::Mat centres;
    std::vector<int> centre_label;
    for (std::size_t c = 0; c < centre_label_.size(); ++c) {
      if (centre_label_[c] == label) continue;
      new_row[c] = static_cast<int>(centre_label.size());
      centres.push_back(centres_.row(static_cast<int>(c)));
      centre_label.push_back(centre_label_[c]);
    }
    for (int& a : assign_) a = a >= 0 ? new_row[static_cast<std::size_t>(a)] : -1;
    centres_ = centres;
    centre_label_ = std::move(centre_label);
  }
  if (idx.empty()) return;
  const int n = static_cast<int>(idx.size());
  const int k = std::min(n, (n + opt_.cluster_size - 1) / opt_.cluster_size);
  cv::Mat pts(n, data_.cols, CV_32F);
  for (int a = 0; a < n; ++a) data_.row(idx[static_cast<std::size_t>(a)]).copyTo(pts.row(a));
  cv::Mat best_labels, centres;
  cluster_rows(pts, k, best_labels, centres);
  const int base = static_cast<int>(centre_label_.size());
  for (int a = 0; a < n; ++a)
    assign_[static_cast<std::size_t>(idx[static_cast<std::size_t>(a)])] = base + best_labels.at<int>(a);
  for (int c = 0; c < k; ++c) {
    centres_.push_back(centres.row(c));
    centre_label_.push_back(label);
  }
}

void Recognizer::refit() {
  const int n = data_.rows;
  // LOF neighbourhoods.
  const int k = std::min(opt_.lof_k, std::max(0, n - 1));
  knn_.assign(static_cast<std::size_t>(n), {});
  kdist_.assign(static_cast<std::size_t>(n), 0.0f);
  lrd_.assign(static_cast<std::size_t>(n), 0.0f);
  if (k > 0) {
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const float* d = dist_.ptr<float>(i);
      std::iota(order.begin(), order.end(), 0);
      std::swap(order[static_cast<std::size_t>(i)], order.back());
      std::nth_element(order.begin(), order.begin() + (k - 1), order.end() - 1,
                       [&](int a, int b) { return d[a] < d[b]; });
      knn_[static_cast<std::size_t>(i)].assign(order.begin(), order.begin() + k);
      float kd = 0;
      for (int j : knn_[static_cast<std::size_t>(i)]) kd = std::max(kd, d[j]);
      kdist_[static_cast<std::size_t>(i)] = kd;
    }
    for (int i = 0; i < n; ++i) {
      const float* d = dist_.ptr<float>(i);
      double reach = 0;
      for (int j : knn_[static_cast<std::size_t>(i)]) reach += std::max(kdist_[static_cast<std::size_t>(j)], d[j]);
      lrd_[static_cast<std::size_t>(i)] = static_cast<float>(k / std::max(reach, 1e-9));
    }
  }
  // Clusters of the people whose samples changed.
  const bool clusters = opt_.c1 == OutlierMethod::Cluster || opt_.c1 == OutlierMethod::ClusterRatio;
  if (clusters) {
    std::sort(dirty_.begin(), dirty_.end());
    dirty_.erase(std::unique(dirty_.begin(), dirty_.end()), dirty_.end());
    for (int l : dirty_) recluster(l);
  }
  dirty_.clear();
  centre_size_.assign(static_cast<std::size_t>(centres_.rows), 0);
  for (int a : assign_)
    if (a >= 0) ++centre_size_[static_cast<std::size_t>(a)];
  // The threshold from scores of the enrolled samples (or of the cohort).
  threshold_ = 0.0;
  person_threshold_.clear();
  if (opt_.c1 == OutlierMethod::None) return;
  if (static_cast<std::size_t>(n) < kMinSamples) {
    threshold_ = kTooFewSamples;  // no decision possible: everyone is unknown
    return;
  }
  if (opt_.rule == ThresholdRule::Cohort) {
    threshold_ = cohort_threshold();
    return;
  }
  const cv::Mat cd = clusters ? centre_distances(data_) : cv::Mat();
  const bool impostor = opt_.rule == ThresholdRule::Impostor && names_.size() >= 3;
  std::vector<double> scores;
  scores.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const float* c = clusters ? cd.ptr<float>(i) : nullptr;
    const double s = impostor ? score(dist_.ptr<float>(i), c, -1, labels_[static_cast<std::size_t>(i)])
                              : score(dist_.ptr<float>(i), c, i, -1);
    if (std::isfinite(s)) scores.push_back(s);
  }
  threshold_ = impostor ? quantile(scores, opt_.far) : quantile(scores, opt_.quantile) * opt_.margin;
}

void Recognizer::set_cohort(const std::map<std::string, std::vector<Feature>>& people) {
  cohort_ = cv::Mat();
  cohort_label_.clear();
  cohort_centres_ = cv::Mat();
  cohort_centre_label_.clear();
  cohort_to_cohort_centres_ = cv::Mat();
  cohort_dist_ = cv::Mat();
  cohort_names_ = 0;
  cohort_raw_ = cv::Mat();
  mean_ = cv::Mat();
  const bool clusters = opt_.c1 == OutlierMethod::Cluster || opt_.c1 == OutlierMethod::ClusterRatio;
  // Centring on the cohort's mean (options().cohort_centre): the mean of
  // every cohort sample, taken before the cohort is put into that space.
  if (centring())
    for (const auto& [person, features] : people)
      for (const auto& f : features) {
        const int d = dims() ? dims() : static_cast<int>(f.size());
        if (static_cast<int>(f.size()) != d) break;  // reported below
        cohort_raw_.push_back(cv::Mat(1, d, CV_32F, const_cast<float*>(f.data())));
      }
  if (!cohort_raw_.empty()) cv::reduce(cohort_raw_, mean_, 0, cv::REDUCE_AVG);
  cohort_raw_ = cv::Mat();
  for (const auto& [person, features] : people) {
    if (features.empty()) continue;
    const int d = dims() ? dims() : static_cast<int>(features.front().size());
    for (const auto& f : features)
      if (static_cast<int>(f.size()) != d)
        throw PeopleError("a cohort feature of '" + person + "' has " + std::to_string(f.size()) + " values where " +
                          std::to_string(d) + " were expected: make the cohort with the enrolled people's extractor");
    const cv::Mat raw = as_rows(features, d);
    const cv::Mat rows = in_space(raw);
    const int n = rows.rows;
    const int who = static_cast<int>(cohort_names_++);
    cohort_.push_back(rows);
    if (!mean_.empty()) cohort_raw_.push_back(raw);
    cohort_label_.insert(cohort_label_.end(), static_cast<std::size_t>(n), who);
    if (clusters) {  // only the cluster detectors use the cohort's centres
      const int k = std::min(n, (n + opt_.cluster_size - 1) / opt_.cluster_size);
      cv::Mat labels, centres;
      cluster_rows(rows, k, labels, centres);
      cohort_centres_.push_back(centres);
      cohort_centre_label_.insert(cohort_centre_label_.end(), static_cast<std::size_t>(k), who);
    }
  }
  if (!cohort_.empty()) {
    const cv::Mat n = squared_norms(cohort_);
    if (clusters)
      cohort_to_cohort_centres_ = cross_distances(cohort_, n, cohort_centres_, squared_norms(cohort_centres_));
    cohort_dist_ = cross_distances(cohort_, n, cohort_, n);
  }
  // The enrolled samples move into the new space: every distance and
  // cluster is recomputed from their features as given.
  if (!raw_.empty()) {
    data_ = in_space(raw_);
    norms_ = squared_norms(data_);
    dist_ = cross_distances(data_, norms_, data_, norms_);
    for (int i = 0; i < dist_.rows; ++i) dist_.at<float>(i, i) = 0.0f;
    for (int l = 0; l < static_cast<int>(names_.size()); ++l) dirty_.push_back(l);
  }
  refit();
}

bool Recognizer::centring() const {
  return opt_.cohort_centre && opt_.rule == ThresholdRule::Cohort && opt_.c1 == OutlierMethod::Distance &&
         opt_.cohort_norm == CohortNorm::None;
}

cv::Mat Recognizer::in_space(const cv::Mat& rows) const { return mean_.empty() ? rows : centre_rows(rows, mean_); }

double Recognizer::centred_cohort_threshold() {
  // Each cohort person's samples are scored in the space centred on the
  // mean of the *other* cohort people (jackknife): centred on a mean that
  // includes them, they would sit farther from everyone than a real
  // stranger does, and the threshold would let strangers in.
  const double total = static_cast<double>(cohort_raw_.rows);
  cv::Mat sum;
  cv::reduce(cohort_raw_, sum, 0, cv::REDUCE_SUM, CV_64F);
  const bool per_person = opt_.cohort_per_person;
  std::vector<double> scores;
  std::vector<std::vector<double>> by_person(per_person ? names_.size() : 0);
  for (int who = 0; who < static_cast<int>(cohort_names_); ++who) {
    cv::Mat own(0, cohort_raw_.cols, CV_32F);
    for (int i = 0; i < cohort_raw_.rows; ++i)
      if (cohort_label_[static_cast<std::size_t>(i)] == who) own.push_back(cohort_raw_.row(i));
    cv::Mat own_sum, mean;
    cv::reduce(own, own_sum, 0, cv::REDUCE_SUM, CV_64F);
    const double rest = total - own.rows;
    if (rest <= 0) continue;  // a cohort of one person: no mean without them
    cv::Mat(((sum - own_sum) / rest)).convertTo(mean, CV_32F);
    const cv::Mat e = centre_rows(raw_, mean), q = centre_rows(own, mean);
    const cv::Mat d = cross_distances(q, squared_norms(q), e, squared_norms(e));
    for (int i = 0; i < d.rows; ++i) {
      if (const double s = nn_distance(d.ptr<float>(i), -1, -1); std::isfinite(s)) scores.push_back(s);
      for (std::size_t l = 0; l < by_person.size(); ++l)
        if (const double s = nn_distance(d.ptr<float>(i), -1, -1, static_cast<int>(l)); std::isfinite(s))
          by_person[l].push_back(s);
    }
  }
  for (std::size_t l = 0; l < by_person.size(); ++l) person_threshold_[l] = quantile(by_person[l], opt_.cohort_far);
  return quantile(scores, opt_.cohort_far);
}

double Recognizer::cohort_threshold() {
  person_threshold_.assign(names_.size(), kNoCohort);
  if (cohort_.empty()) return kNoCohort;
  if (!mean_.empty()) return centred_cohort_threshold();
  // Each cohort sample scored as a stranger would be, its own cohort
  // person left out of d2: against the nearest enrolled person (one
  // threshold), and against each enrolled person (theirs).
  const bool clusters = opt_.c1 == OutlierMethod::Cluster || opt_.c1 == OutlierMethod::ClusterRatio;
  const cv::Mat d = clusters ? cv::Mat() : row_distances(cohort_);
  const cv::Mat cd = clusters ? centre_distances(cohort_) : cv::Mat();
  const bool per_person = opt_.cohort_per_person && (clusters || opt_.c1 == OutlierMethod::Distance);
  std::vector<double> scores;
  std::vector<std::vector<double>> by_person(per_person ? names_.size() : 0);
  scores.reserve(static_cast<std::size_t>(cohort_.rows));
  for (int i = 0; i < cohort_.rows; ++i) {
    const int who = cohort_label_[static_cast<std::size_t>(i)];
    const float* cc = clusters ? cohort_to_cohort_centres_.ptr<float>(i) : nullptr;
    auto scored = [&](int only) {
      switch (opt_.c1) {
        case OutlierMethod::ClusterRatio: return cluster_score(cd.ptr<float>(i), -1, -1, true, cc, who, only);
        case OutlierMethod::Cluster: return cluster_score(cd.ptr<float>(i), -1, -1, false, nullptr, -1, only);
        case OutlierMethod::Distance:
          return cohort_normalise(nn_distance(d.ptr<float>(i), -1, -1, only), cohort_dist_.ptr<float>(i), who);
        case OutlierMethod::Lof: return lof_score(d.ptr<float>(i), -1, -1);
        case OutlierMethod::None: break;
      }
      return 0.0;
    };
    if (const double s = scored(-1); std::isfinite(s)) scores.push_back(s);
    for (std::size_t l = 0; l < by_person.size(); ++l)
      if (const double s = scored(static_cast<int>(l)); std::isfinite(s)) by_person[l].push_back(s);
  }
  for (std::size_t l = 0; l < by_person.size(); ++l) person_threshold_[l] = quantile(by_person[l], opt_.cohort_far);
  return quantile(scores, opt_.cohort_far);
}

double Recognizer::cohort_normalise(double d1, const float* cd, int exclude_cohort) const {
  if (opt_.cohort_norm == CohortNorm::None || !std::isfinite(d1)) return d1;
  std::vector<double> nearest(cohort_names_, kInf);
  for (int j = 0; j < cohort_.rows; ++j) {
    const int who = cohort_label_[static_cast<std::size_t>(j)];
    if (who != exclude_cohort)
      nearest[static_cast<std::size_t>(who)] = std::min(nearest[static_cast<std::size_t>(who)], static_cast<double>(cd[j]));
  }
  std::erase_if(nearest, [](double v) { return !std::isfinite(v); });
  if (nearest.empty()) return d1;
  if (opt_.cohort_norm == CohortNorm::Ratio) {
    const double m = *std::min_element(nearest.begin(), nearest.end());
    return m > 0 ? d1 / m : kInf;
  }
  const double mean = std::accumulate(nearest.begin(), nearest.end(), 0.0) / static_cast<double>(nearest.size());
  double var = 0;
  for (double v : nearest) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / static_cast<double>(nearest.size()));
  // exp keeps the score positive (thresholds and scores / threshold as for
  // the other detectors) and the order of the z-scores.
  return std::exp((d1 - mean) / std::max(sd, 1e-6));
}

double Recognizer::score(const float* dists, const float* centre_dists, int exclude, int exclude_label) const {
  switch (opt_.c1) {
    case OutlierMethod::Lof: return lof_score(dists, exclude, exclude_label);
    case OutlierMethod::Cluster: return cluster_score(centre_dists, exclude, exclude_label, false);
    case OutlierMethod::ClusterRatio: return cluster_score(centre_dists, exclude, exclude_label, true);
    case OutlierMethod::Distance: return nn_distance(dists, exclude, exclude_label);
    case OutlierMethod::None: return 0.0;
  }
  return 0.0;
}

double Recognizer::nn_distance(const float* d, int exclude, int exclude_label, int only_label) const {
  double best = kInf;
  for (int j = 0; j < data_.rows; ++j)
    if (j != exclude && labels_[static_cast<std::size_t>(j)] != exclude_label &&
        (only_label < 0 || labels_[static_cast<std::size_t>(j)] == only_label))
      best = std::min(best, static_cast<double>(d[j]));
  return best;
}

double Recognizer::lof_score(const float* d, int exclude, int exclude_label) const {
  // Impostor scores keep the other samples' densities as fitted with every
  // person (an approximation: refitting LOF per person left out costs n^2).
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(data_.rows));
  for (int j = 0; j < data_.rows; ++j)
    if (j != exclude && labels_[static_cast<std::size_t>(j)] != exclude_label) order.push_back(j);
  const int k = std::min(opt_.lof_k, static_cast<int>(order.size()));
  if (k < 1) return kInf;
  std::nth_element(order.begin(), order.begin() + (k - 1), order.end(), [&](int a, int b) { return d[a] < d[b]; });
  double reach = 0, lrd_sum = 0;
  for (int a = 0; a < k; ++a) {
    const auto j = static_cast<std::size_t>(order[static_cast<std::size_t>(a)]);
    reach += std::max(static_cast<double>(kdist_[j]), static_cast<double>(d[j]));
    lrd_sum += lrd_[j];
  }
  const double lrd_q = k / std::max(reach, 1e-9);
  return (lrd_sum / k) / lrd_q;
}

double Recognizer::cluster_score(const float* cd, int exclude, int exclude_label, bool ratio, const float* cohort_cd,
                                 int exclude_cohort, int only_label) const {
  // Nearest centre of each person; a sample left out is taken out of its
  // own centre: |q - c'| = m / (m - 1) |q - c| for the centre c of m samples.
  std::vector<double> best(names_.size(), kInf);
  const int own = exclude >= 0 ? assign_[static_cast<std::size_t>(exclude)] : -1;
  for (int c = 0; c < centres_.rows; ++c) {
    const int l = centre_label_[static_cast<std::size_t>(c)];
    if (l == exclude_label) continue;
    double d = cd[c];
    if (c == own) {
      const int m = centre_size_[static_cast<std::size_t>(c)];
      if (m <= 1) continue;  // the cluster is the sample alone
      d *= static_cast<double>(m) / (m - 1);
    }
    best[static_cast<std::size_t>(l)] = std::min(best[static_cast<std::size_t>(l)], d);
  }
  const auto first = only_label >= 0 ? best.begin() + only_label : std::min_element(best.begin(), best.end());
  if (first == best.end()) return kInf;
  const double d1 = *first;
  if (!ratio) return d1;
  double d2 = kInf;
  for (auto it = best.begin(); it != best.end(); ++it)
    if (it != first) d2 = std::min(d2, *it);
  if (cohort_cd)
    for (int c = 0; c < cohort_centres_.rows; ++c)
      if (cohort_centre_label_[static_cast<std::size_t>(c)] != exclude_cohort)
        d2 = std::min(d2, static_cast<double>(cohort_cd[c]));
  return std::isfinite(d2) && d2 > 0 ? d1 * d1 / d2 : d1;
}

cv::Mat Recognizer::centre_distances(const cv::Mat& q) const {
  if (centres_.empty()) return cv::Mat(q.rows, 1, CV_32F, cv::Scalar(0));
  return cross_distances(q, squared_norms(q), centres_, squared_norms(centres_));
}

cv::Mat Recognizer::row_distances(const cv::Mat& q) const {
  if (data_.empty()) return cv::Mat(q.rows, 1, CV_32F, cv::Scalar(kInf));
  const cv::Mat nq = squared_norms(q);
  return cross_distances(q, nq, data_, norms_);
}

double Recognizer::raw_score(const Feature& feature) const { return raw_score(feature, -1); }

double Recognizer::raw_score(const Feature& feature, int only_label) const {
  if (data_.empty()) return kInf;
  if (static_cast<int>(feature.size()) != data_.cols)
    throw PeopleError("a feature has " + std::to_string(feature.size()) + " values where " +
                      std::to_string(data_.cols) + " were expected: use the extractor the people were enrolled with");
  const cv::Mat q = in_space(cv::Mat(1, data_.cols, CV_32F, const_cast<float*>(feature.data())));
  const cv::Mat d = row_distances(q);
  const bool clusters = opt_.c1 == OutlierMethod::Cluster || opt_.c1 == OutlierMethod::ClusterRatio;
  const cv::Mat cd = clusters ? centre_distances(q) : cv::Mat();
  if (opt_.rule == ThresholdRule::Cohort && opt_.c1 == OutlierMethod::ClusterRatio && !cohort_.empty()) {
    const cv::Mat qc = cross_distances(q, squared_norms(q), cohort_centres_, squared_norms(cohort_centres_));
    return cluster_score(cd.ptr<float>(0), -1, -1, true, qc.ptr<float>(0), -1, only_label);
  }
  if (only_label >= 0 && clusters)
    return cluster_score(cd.ptr<float>(0), -1, -1, opt_.c1 == OutlierMethod::ClusterRatio, nullptr, -1, only_label);
  if (opt_.rule == ThresholdRule::Cohort && opt_.c1 == OutlierMethod::Distance && !cohort_.empty()) {
    const cv::Mat qc = cross_distances(q, squared_norms(q), cohort_, squared_norms(cohort_));
    return cohort_normalise(nn_distance(d.ptr<float>(0), -1, -1, only_label), qc.ptr<float>(0), -1);
  }
  return score(d.ptr<float>(0), clusters ? cd.ptr<float>(0) : nullptr, -1, -1);
}

std::vector<std::size_t> novel_samples(const std::vector<Feature>& candidates, const std::vector<Feature>& existing,
                                       double min_distance) {
  auto far_from = [&](const Feature& f, const Feature& g) {
    if (f.size() != g.size()) return true;
    double s = 0;
    for (std::size_t i = 0; i < f.size(); ++i) s += (static_cast<double>(f[i]) - g[i]) * (static_cast<double>(f[i]) - g[i]);
    return std::sqrt(s) > min_distance;
  };
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Feature& f = candidates[i];
    bool novel = std::all_of(existing.begin(), existing.end(), [&](const Feature& g) { return far_from(f, g); });
    for (std::size_t k : kept) novel = novel && far_from(f, candidates[k]);
    if (novel) kept.push_back(i);
  }
  return kept;
}

Identity Recognizer::identify(const Feature& feature) const {
  Identity id;
  if (data_.empty()) {
    id.score = kInf;
    id.distance = kInf;
    return id;
  }
  double raw = raw_score(feature);  // also checks the length
  const cv::Mat q = in_space(cv::Mat(1, data_.cols, CV_32F, const_cast<float*>(feature.data())));
  const cv::Mat d = row_distances(q);
  cv::Point min_loc;
  double min_val = 0;
  cv::minMaxLoc(d, &min_val, nullptr, &min_loc, nullptr);
  id.distance = min_val;
  id.nearest = names_[static_cast<std::size_t>(labels_[static_cast<std::size_t>(min_loc.x)])];
  const std::size_t own = samples(id.nearest);
  if (own < opt_.min_person_samples) {
    id.score = kInf;
    id.warning = "the nearest enrolled person, " + id.nearest + ", has only " + std::to_string(own) +
                 (own == 1 ? " sample" : " samples") + ", too few to tell them from a stranger: enrol at least " +
                 std::to_string(opt_.min_person_samples) + " images of them";
  } else if (opt_.c1 == OutlierMethod::None) {
    id.known = true;
  } else if (threshold_ == kNoCohort) {
    id.score = kInf;
    id.warning = "no background cohort (faces of people never enrolled) to tell strangers by, so no face is named";
  } else if (threshold_ < 0) {
    id.score = kInf;  // too few samples to judge
  } else {
    double t = threshold_;
    const int label = label_.at(id.nearest);
    if (opt_.rule == ThresholdRule::Cohort && static_cast<std::size_t>(label) < person_threshold_.size() &&
        person_threshold_[static_cast<std::size_t>(label)] >= 0) {
      // The nearest person's own threshold, and the score against them.
      t = person_threshold_[static_cast<std::size_t>(label)];
      raw = raw_score(feature, label);
    }
    id.score = t > 0 ? raw / t : (raw > 0 ? kInf : 0.0);
    id.known = raw <= t;
  }
  if (id.known) id.person = id.nearest;
  return id;
}

}  // namespace hestia::perception::people
