// The PCD header check both point-cloud readers share (pcd_header.hpp says
// why it is strict). No PCL here: it runs before PCL sees the file.
#include "hestia/perception/pcd_header.hpp"

#include <array>
#include <fstream>
#include <locale>
#include <sstream>

namespace hestia::perception::pcd {

HeaderError::HeaderError(const std::filesystem::path& file, int line, const std::string& problem)
    : std::runtime_error(file.string() + ":" + std::to_string(line) + ":1: not a readable PCD file: " + problem),
      file_(file),
      line_(line),
      problem_(problem) {}

std::uint64_t Header::point_step() const {
  std::uint64_t step = 0;
  for (const Field& f : fields) step += std::uint64_t{f.size} * f.count;
  return step;
}

const Field* Header::field(std::string_view name) const {
  for (const Field& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {

constexpr std::size_t kMaxLine = 4096;
constexpr int kMaxLines = 256;
constexpr std::uint64_t kMaxPoints = 100'000'000;
constexpr std::uint64_t kMaxCount = 1'000'000;
constexpr std::uint64_t kMaxPointBytes = 1ULL << 20;
constexpr std::uint64_t kMaxCloudBytes = 2ULL << 30;
// LZF (PCL's binary_compressed) encodes at most 264 bytes in 3: no valid
// body expands more than that.
constexpr std::uint64_t kLzfMaxRatio = 88, kLzfMaxRun = 264;

// The header's keys in the order PCD v0.7 gives them (PCL needs SIZE before
// TYPE before COUNT before POINTS; the spec asks for all of it).
enum Key { kVersion, kFields, kSize, kType, kCount, kWidth, kHeight, kViewpoint, kPoints, kData, kKeys };
constexpr std::array<std::string_view, kKeys> kNames = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                        "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

class Checker {
 public:
  explicit Checker(const std::filesystem::path& file) : file_(file) {}

  Header run() {
    std::ifstream in(file_, std::ios::binary);
    if (!in) fail("cannot be opened for reading (check the path and its permissions)");
    std::string line;
    int last = -1;
    bool seen[kKeys] = {};
    while (!seen[kData]) {
      if (line_ >= kMaxLines) fail("no DATA line in its first " + std::to_string(kMaxLines) + " lines");
      if (!std::getline(in, line)) fail("no DATA line: the header ends early");
      ++line_;
      if (line.size() > kMaxLine) fail("a header line longer than " + std::to_string(kMaxLine) + " bytes");
      if (line.empty()) continue;  // PCL skips empty lines too
      if (line[0] == '#') continue;
      if (line.back() == '\r') line.pop_back();
      // PCL would not skip it (it is not empty) nor read a key from it.
      if (line.empty()) fail("a line holding only a carriage return");
      const std::vector<std::string> words = split(line);
      const int key = key_of(words[0]);
      if (key < 0)
        fail("'" + words[0] + "' is not a PCD header key (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, " +
             "VIEWPOINT, POINTS, DATA)");
      if (seen[key]) fail("a second " + std::string(kNames[key]) + " line");
      if (key < last)
        fail(std::string(kNames[key]) + " after " + std::string(kNames[last]) +
             ": the header lines must be in the order VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, "
             "POINTS, DATA");
      seen[key] = true;
      last = key;
      take(static_cast<Key>(key), words);
    }
    for (Key k : {kFields, kSize, kType, kWidth, kPoints})
      if (!seen[k]) fail("no " + std::string(kNames[k]) + " line before DATA");
    h_.data_offset = static_cast<std::uint64_t>(in.tellg());
    h_.data_line = line_;
    check_after_data(in);
    line_ = h_.data_line;  // what the data lacks is the DATA line's to say
    check_sizes(in);
    return h_;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { throw HeaderError(file_, line_, problem); }

  // PCL splits on spaces, tabs and carriage returns (and its number reads
  // on any white space): other control characters would be read differently
  // by the two, so they are refused, as is white space before the key.
  std::vector<std::string> split(const std::string& line) const {
    if (line[0] == ' ' || line[0] == '\t') fail("white space before the key");
    std::vector<std::string> words;
    std::string w;
    for (char c : line) {
      const auto u = static_cast<unsigned char>(c);
      if (c == ' ' || c == '\t') {
        if (!w.empty()) words.push_back(std::move(w));
        w.clear();
      } else if (u < 0x20 || u == 0x7f) {
        fail("a control character (byte " + std::to_string(u) + ") in a header line");
      } else {
        w += c;
      }
    }
    if (!w.empty()) words.push_back(std::move(w));
    return words;
  }

  static int key_of(const std::string& word) {
    for (int k = 0; k < kKeys; ++k)
      if (word == kNames[k]) return k;
    return -1;
  }

  std::uint64_t number(const std::string& word, std::uint64_t most, const char* what) const {
    if (word.empty() || word.size() > 9 || word.find_first_not_of("0123456789") != std::string::npos)
      fail(std::string(what) + " '" + word + "' is not a whole number");
    const std::uint64_t v = std::stoull(word);
    if (v > most) fail(std::string(what) + " " + word + " is more than " + std::to_string(most));
    return v;
  }

  // One value per field (SIZE, TYPE, COUNT).
  void per_field(Key key, const std::vector<std::string>& words) const {
    if (words.size() - 1 != h_.fields.size())
      fail(std::string(kNames[key]) + " has " + std::to_string(words.size() - 1) + " entries for " +
           std::to_string(h_.fields.size()) + " FIELDS");
  }

  // One value (WIDTH, HEIGHT, POINTS).
  std::uint64_t single(Key key, const std::vector<std::string>& words, std::uint64_t most) const {
    if (words.size() != 2) fail(std::string(kNames[key]) + " takes one number");
    return number(words[1], most, kNames[key].data());
  }

  void take(Key key, const std::vector<std::string>& words) {
    switch (key) {
      case kVersion:
        break;
      case kFields:
        if (words.size() < 2) fail("FIELDS names no field");
        for (std::size_t i = 1; i < words.size(); ++i) h_.fields.push_back({words[i], 4, 'F', 1});
        break;
      case kSize:
        per_field(key, words);
        for (std::size_t i = 1; i < words.size(); ++i) {
          const auto s = number(words[i], 8, "SIZE");
          if (s != 1 && s != 2 && s != 4 && s != 8) fail("SIZE " + words[i] + ": a PCD field is 1, 2, 4 or 8 bytes");
          h_.fields[i - 1].size = static_cast<unsigned>(s);
        }
        break;
      case kType:
        per_field(key, words);
        for (std::size_t i = 1; i < words.size(); ++i) {
          Field& f = h_.fields[i - 1];
          if (words[i] != "I" && words[i] != "U" && words[i] != "F")
            fail("TYPE '" + words[i] + "' of field " + f.name + ": a PCD TYPE is I, U or F");
          f.type = words[i][0];
          if (f.type == 'F' && f.size != 4 && f.size != 8)
            fail("field " + f.name + " is TYPE F with SIZE " + std::to_string(f.size) + ": a float is 4 or 8 bytes");
        }
        break;
      case kCount:
        per_field(key, words);
        // PCL drops a field with COUNT 0 but keeps its SIZE and TYPE, and
        // reads the others misaligned (fuzz target pcd).
        for (std::size_t i = 1; i < words.size(); ++i) {
          const auto c = number(words[i], kMaxCount, "COUNT");
          if (c == 0) fail("a COUNT of 0 (field " + h_.fields[i - 1].name + "): each field has 1 or more elements");
          h_.fields[i - 1].count = static_cast<unsigned>(c);
        }
        break;
      case kWidth:
        h_.width = single(key, words, kMaxPoints);
        break;
      case kHeight:
        h_.height = single(key, words, kMaxPoints);
        if (h_.height == 0) fail("HEIGHT 0: an unorganized cloud has HEIGHT 1");
        break;
      case kViewpoint:
        if (words.size() != 8) fail("VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)");
        for (std::size_t i = 1; i < words.size(); ++i) {
          std::size_t used = 0;
          double v = 0;
          try {
            v = std::stod(words[i], &used);
          } catch (const std::exception&) {
            used = 0;
          }
          if (used != words[i].size() || !(v - v == 0.0)) fail("VIEWPOINT '" + words[i] + "' is not a finite number");
        }
        break;
      case kPoints:
        h_.points = single(key, words, kMaxPoints);
        if (h_.width * h_.height != h_.points)
          fail("WIDTH x HEIGHT (" + std::to_string(h_.width) + " x " + std::to_string(h_.height) + ") is not POINTS (" +
               std::to_string(h_.points) + ")");
        break;
      case kData:
        if (words.size() != 2 || (words[1] != "ascii" && words[1] != "binary" && words[1] != "binary_compressed"))
          fail("DATA must be ascii, binary or binary_compressed");
        h_.data = words[1] == "ascii" ? Encoding::ascii : words[1] == "binary" ? Encoding::binary
                                                                                : Encoding::binary_compressed;
        break;
      case kKeys:
        break;
    }
  }

  // PCL's readHeader does not stop at DATA: it reads on while the next
  // line (empty lines and '#' comments skipped) starts with a header key,
  // matched by prefix, and takes it as header. A FIELDS line after DATA
  // then gave the body reader a larger point than the buffer it had sized
  // at POINTS: a heap overflow in readBodyASCII (the fuzz target pcd; the
  // heap corruption that kept pcd out of the CI smoke run).
  void check_after_data(std::ifstream& in) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_;
      if (line.empty()) continue;
      std::istringstream words(line);
      words.imbue(std::locale::classic());
      std::string first;
      words >> first;
      if (!first.empty() && first[0] == '#') continue;
      for (std::string_view key : kNames)
        if (first.compare(0, key.size(), key) == 0)
          fail("a " + std::string(key) + " line after DATA, which PCL would take as header: the data must follow DATA");
      if (first.compare(0, 7, "COLUMNS") == 0)
        fail("a COLUMNS line after DATA, which PCL would take as header: the data must follow DATA");
      break;
    }
    in.clear();
  }

  // What the header promises against what the file holds: PCL allocates
  // the promised points before it reads a byte of them.
  void check_sizes(std::ifstream& in) {
    const std::uint64_t step = h_.point_step();
    if (step > kMaxPointBytes)
      fail("a point of " + std::to_string(step) + " bytes (the sum of SIZE x COUNT): more than 1 MiB");
    const std::uint64_t bytes = h_.points * step;
    if (bytes > kMaxCloudBytes) fail("POINTS x the point's bytes is " + std::to_string(bytes) + ": more than 2 GiB");
    in.seekg(0, std::ios::end);
    const auto end = static_cast<std::uint64_t>(in.tellg());
    const std::uint64_t rest = end > h_.data_offset ? end - h_.data_offset : 0;
    switch (h_.data) {
      case Encoding::ascii: {
        std::uint64_t values = 0;
        for (const Field& f : h_.fields) values += f.count;
        if (rest < h_.points * values)
          fail("the ascii data is shorter than POINTS x the fields' values (" + std::to_string(h_.points * values) +
               " characters at least)");
        break;
      }
      case Encoding::binary:
        if (rest < bytes)
          fail("the binary data is shorter than POINTS says (" + std::to_string(rest) + " bytes for " +
               std::to_string(bytes) + ")");
        break;
      case Encoding::binary_compressed: {
        std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
        in.clear();
        in.seekg(static_cast<std::streamoff>(h_.data_offset));
        if (rest < 8 || !in.read(reinterpret_cast<char*>(sizes), sizeof sizes)) fail("the compressed data is missing");
        if (sizes[0] > rest - 8) fail("the compressed data is shorter than its size word says");
        if (sizes[1] != bytes)
          fail("the compressed data does not hold WIDTH x HEIGHT points (" + std::to_string(sizes[1]) + " bytes for " +
               std::to_string(bytes) + ")");
        if (sizes[1] > std::uint64_t{sizes[0]} * kLzfMaxRatio + kLzfMaxRun)
          fail("the compressed data cannot expand to POINTS points (" + std::to_string(sizes[0]) + " bytes for " +
               std::to_string(sizes[1]) + ")");
        break;
      }
    }
  }

  const std::filesystem::path& file_;
  Header h_;
  int line_ = 0;
};

}  // namespace

Header check_header(const std::filesystem::path& file) { return Checker(file).run(); }

}  // namespace hestia::perception::pcd
