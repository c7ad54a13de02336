// The background cohort's features: faces of people who are never enrolled
// (docs/people.md, "The background cohort"), read from a folder and, when
// asked, kept in a cache file so that `hestia people identify` does not
// extract them again on every run (100 faces through the face net: 1.1 s;
// read back from the cache: about a millisecond, bench/people_bench.cpp).
//
// Contract
// - The folder holds one sub-folder per cohort person, named by the
//   person; each file in it but `*.md` is one face image, used as an
//   aligned crop (aligned_crop(), detect.hpp), or, given a detector
//   (`through`), cut as that detector would cut it in a whole frame
//   (photo_as_detected()). People and images are taken in name order, so
//   the result does not depend on the file system.
// - The cache is a file in `cache_dir` named by a hash of its key: the
//   extractor's id(), the framing (aligned, or the detector's id()), the
//   folder, and every image's relative path, size and modification time. A file whose key, layout or length does not
//   match exactly is ignored and rewritten, so an edited cohort, another
//   extractor or a damaged cache is never read as features. The cache is
//   written to a temporary file and renamed (a reader never sees half a
//   file); at most kMaxCacheFiles cohort caches are kept in cache_dir, the
//   least recently written removed first. A cache that cannot be read or
//   written is skipped silently: it only saves time.
// - Thread safety: none of its own; concurrent callers on one cache_dir
//   are safe (rename is atomic), the last writer wins.
// - Throws PeopleError for an image that cannot be read (read_image()) or
//   for `through` with a target other than faces,
//   and whatever the extractor throws.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hestia/perception/people/detect.hpp"
#include "hestia/perception/people/features.hpp"

namespace hestia::perception::people {

using CohortFeatures = std::map<std::string, std::vector<Feature>>;

inline constexpr std::size_t kMaxCacheFiles = 8;

// Every cohort person's features (see above). An empty `cache_dir` means
// no cache. `from_cache`, when given, says whether they were read back.
// `through`: cut each face as this detector would (faces only).
CohortFeatures cohort_features(const std::filesystem::path& dir, const FeatureExtractor& extractor, Target target,
                               const std::filesystem::path& cache_dir = {}, bool* from_cache = nullptr,
                               const FaceDetector* through = nullptr);

}  // namespace hestia::perception::people
