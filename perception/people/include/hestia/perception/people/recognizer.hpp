// The person identification memory (thesis section 5.4): features of
// enrolled people, C1 deciding known or unknown, C2 naming who.
//
// Contract
// - C2 is 1-nearest-neighbour over every enrolled sample (Euclidean
//   distance). C1 is an outlier detector fitted on the enrolled samples
//   only (no unknown people are needed): Local Outlier Factor (Breunig et
//   al. 2000), or a clustering-based detector after He et al. 2003 (each
//   person's samples clustered with k-means into groups of about
//   `cluster_size`; a face is scored by its distance d1 to the nearest
//   cluster centre, as CBLOF scores points of large clusters), or the same
//   clusters with the score d1 * d1 / d2, d2 the distance to the nearest
//   centre of any other person (a face about as near to a second person as
//   to the nearest is ambiguous, as a stranger's face tends to be; with one
//   person enrolled the score is d1). C1 needs
//   at least 3 enrolled samples; with fewer, every face is unknown. Which
//   is the default, and why, is measured in docs/people.md (Table 5.4 style).
// - Online: add() and remove() update the model without refitting it from
//   scratch: pairwise distances are kept, only the new rows are computed,
//   and the cluster detectors re-cluster only the person who changed.
// - Threshold: C1 calls a face unknown when its score exceeds a threshold
//   set from the enrolled samples themselves. ThresholdRule::Impostor
//   (default): each enrolled sample is scored as if its person were not
//   enrolled (every sample of that person left out), and the threshold is
//   the `far` quantile of those impostor scores, so that about `far` of
//   enrolled people posing as strangers would be accepted. It needs 3
//   enrolled people (2 left when one is out); LOF's impostor scores keep
//   the other samples' densities as fitted with everyone. With fewer, and with
//   ThresholdRule::Genuine, the threshold is the `quantile` of the samples'
//   leave-one-out scores, times `margin`. identify() reports the score
//   divided by the threshold, so 1.0 is the boundary for any detector.
// - Background cohort (ThresholdRule::Cohort, the default): faces of people
//   who are never enrolled (set_cohort; Hestia ships some, docs/people.md).
//   They are clustered like enrolled people; with the cluster detectors
//   the d2 of the ratio score is taken over the other enrolled people *and*
//   the cohort, and the threshold is the `far` quantile of the scores of
//   the cohort's own samples (each scored with its cohort person left
//   out): about `far` of strangers like the cohort's are accepted, however
//   many people are enrolled. With no cohort the rule cannot judge: every
//   face is unknown with a warning (Identity::warning).
// - Centring (cohort_centre, off by default; the distance detector with the cohort
//   rule and no cohort_norm): every feature, enrolled, cohort or queried, is
//   taken minus the mean of the cohort's samples and rescaled to unit
//   length, so that what all faces share weighs nothing in a distance. The
//   cohort's own scores, which set the threshold, are taken in the space
//   centred on the mean of the other cohort people (jackknife), as a
//   stranger's would be. Identity::distance is in that space.
// - Trust: a face whose nearest enrolled person has fewer than
//   `min_person_samples` samples is unknown with a warning, under every
//   rule (a threshold says nothing about a person it barely knows).
// - All features must have the same length (the first add() sets it).
// - Thread safety: const members may run concurrently; add() and remove()
//   need exclusive access.
// - Errors: PeopleError (a feature of the wrong length, an empty name).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hestia/perception/people/features.hpp"

namespace hestia::perception::people {

// Distance: the distance to the nearest sample, the threshold-only rule a
// single recogniser uses (for comparison). None: everyone is known.
// ClusterRatio: the clusters, scored d1 * d1 / d2 (above).
enum class OutlierMethod { Lof, Cluster, ClusterRatio, Distance, None };
const char* to_string(OutlierMethod m);
// "lof", "cluster", "cluster-ratio", "distance", "none"; throws PeopleError
// naming the text.
OutlierMethod outlier_method_from_string(const std::string& text);

enum class ThresholdRule { Cohort, Impostor, Genuine };
// How the distance detector's score is normalised against the cohort
// (ThresholdRule::Cohort only): None, the distance d1 to the nearest
// enrolled sample; Ratio, d1 / the distance to the nearest cohort person;
// TNorm, (d1 - mean) / standard deviation of the face's distances to each
// cohort person (its nearest sample).
enum class CohortNorm { None, Ratio, TNorm };
const char* to_string(CohortNorm n);
const char* to_string(ThresholdRule r);

struct RecognizerOptions {
  OutlierMethod c1 = OutlierMethod::Distance;      // measured best with the cohort rule: docs/people.md
  ThresholdRule rule = ThresholdRule::Cohort;      // measured best: docs/people.md
  int lof_k = 3;                // neighbours for LOF
  int cluster_size = 4;         // samples per cluster (a person with n samples gets ceil(n / 4))
  double far = 0.05;            // Impostor: quantile of the enrolled impostor scores
  double cohort_far = 0.02;     // Cohort: quantile of the cohort's scores
  CohortNorm cohort_norm = CohortNorm::None;  // Cohort with the distance detector
  bool cohort_per_person = false;  // Cohort: a threshold per enrolled person (else one for all)
  // Cohort, distance detector, no cohort_norm: features centred on the
  // cohort's mean and rescaled to unit length before any distance (below).
  // Off: measured, not adopted (docs/people.md, "Centring on the cohort").
  bool cohort_centre = false;
  std::size_t min_person_samples = 3;  // fewer: unknown, with a warning
  double quantile = 0.95;       // Genuine: of the leave-one-out scores of enrolled samples
  double margin = 1.03;         // Genuine: threshold = quantile score * margin
};

struct Identity {
  std::optional<std::string> person;  // the name, when known
  bool known = false;
  double score = 0.0;     // C1 score / threshold: <= 1 known, > 1 unknown (0 with C1 None)
  double distance = 0.0;  // to the nearest enrolled sample (Euclidean)
  std::string nearest;    // C2's answer even when C1 says unknown (empty if no one is enrolled)
  // Not empty when C1 could not judge (no cohort for the cohort rule, or
  // the nearest person has too few samples): then known is false and the
  // text says why and what to do.
  std::string warning;
};

class Recognizer {
 public:
  explicit Recognizer(RecognizerOptions options = {});

  // Adds samples of `person` (a new or an enrolled one).
  void add(const std::string& person, const std::vector<Feature>& features);
  // Removes every sample of `person`; returns how many there were.
  std::size_t remove(const std::string& person);

  // The background cohort: samples of people never enrolled, by person
  // (replaces any earlier cohort; an empty map removes it). Features must
  // have the enrolled samples' length. Cohort people are never named.
  void set_cohort(const std::map<std::string, std::vector<Feature>>& people);
  std::size_t cohort_people() const { return cohort_names_; }

  // C1 then C2. With nobody enrolled: unknown, score infinite.
  Identity identify(const Feature& feature) const;

  std::size_t samples() const { return static_cast<std::size_t>(data_.rows); }
  std::size_t samples(const std::string& person) const;
  std::vector<std::string> people() const;  // sorted
  double threshold() const { return threshold_; }
  const RecognizerOptions& options() const { return opt_; }

  // C1's raw score of a feature (higher is more unusual), for evaluation.
  double raw_score(const Feature& feature) const;

 private:
  void refit();                       // kNN, lrd, clusters of changed people, threshold
  void recluster(int label);
  // Scores leaving out the sample `exclude` (leave-one-out) or every sample
  // of the person `exclude_label` (impostor); -1 for none.
  // `dists`: the query's distances to the samples; `centre_dists`: to the
  // cluster centres.
  double score(const float* dists, const float* centre_dists, int exclude, int exclude_label) const;
  double lof_score(const float* dists, int exclude, int exclude_label) const;
  // `cohort_dists`: the query's distances to the cohort centres (null: no
  // cohort in d2); `exclude_cohort`: a cohort person left out, -1 for none.
  // `only_label` >= 0: d1 is the distance to that person (per-person
  // cohort thresholds), not to the nearest.
  double cluster_score(const float* centre_dists, int exclude, int exclude_label, bool ratio,
                       const float* cohort_dists = nullptr, int exclude_cohort = -1, int only_label = -1) const;
  // The cohort rule's threshold (kNoCohort without a cohort); fills
  // person_threshold_ too.
  double cohort_threshold();
  double raw_score(const Feature& feature, int only_label) const;
  bool centring() const;                            // options ask for centring
  cv::Mat in_space(const cv::Mat& rows) const;      // centred when mean_ is set
  double centred_cohort_threshold();                // the jackknife cohort scores' quantile
  // d1 normalised (options().cohort_norm) by the face's distances to the
  // cohort samples, the cohort person `exclude_cohort` left out.
  double cohort_normalise(double d1, const float* cohort_dists, int exclude_cohort) const;
  int dims() const { return data_.empty() ? cohort_.cols : data_.cols; }
  double nn_distance(const float* dists, int exclude, int exclude_label, int only_label = -1) const;
  cv::Mat row_distances(const cv::Mat& q) const;     // 1 x n Euclidean
  cv::Mat centre_distances(const cv::Mat& q) const;  // rows(q) x centres Euclidean

  RecognizerOptions opt_;
  std::vector<std::string> names_;     // label -> name
  std::map<std::string, int> label_;   // name -> label
  cv::Mat data_;                       // n x d, CV_32F, in the space (centred when mean_ is set)
  cv::Mat raw_;                        // n x d, the features as given
  cv::Mat mean_;                       // 1 x d, the cohort's mean (empty: no centring)
  cv::Mat cohort_raw_;                 // cohort samples as given (only when centring)
  cv::Mat norms_;                      // n x 1, squared norms
  std::vector<int> labels_;            // n
  cv::Mat dist_;                       // n x n Euclidean, CV_32F
  // LOF state per sample: k-distance and local reachability density.
  std::vector<float> kdist_, lrd_;
  std::vector<std::vector<int>> knn_;
  // Clusters: centre rows and the person each belongs to.
  cv::Mat centres_;
  std::vector<int> centre_label_;
  std::vector<int> assign_;            // sample -> centre row
  std::vector<int> centre_size_;       // samples per centre
  std::vector<int> dirty_;             // labels to re-cluster
  // Cohort: samples, the cohort person of each, their clusters.
  cv::Mat cohort_;
  std::vector<int> cohort_label_;
  cv::Mat cohort_centres_;
  std::vector<int> cohort_centre_label_;
  cv::Mat cohort_to_cohort_centres_;   // cohort samples x cohort centres
  cv::Mat cohort_dist_;                // cohort samples x cohort samples
  std::size_t cohort_names_ = 0;
  std::vector<double> person_threshold_;  // label -> cohort threshold (cohort_per_person)
  double threshold_ = 0.0;
};

// Indices of the candidates worth keeping as new samples of a person: those
// farther than `min_distance` from the person's `existing` samples and
// from the candidates kept before them. Near-duplicates (the same pose in
// consecutive video frames) add nothing to KNN and would shrink C1's
// leave-one-out scores, hence its threshold. 0.10 is below the distance,
// with the default LBP pyramid, of an image to its own JPEG re-encoding
// (0.11-0.14 at quality 95, s01-s15's first images; 0.15 was that rule
// for the single 5 x 6 grid, whose distances are about 1.5 times larger).
std::vector<std::size_t> novel_samples(const std::vector<Feature>& candidates, const std::vector<Feature>& existing,
                                       double min_distance = 0.10);

}  // namespace hestia::perception::people
