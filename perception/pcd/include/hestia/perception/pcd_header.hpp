// The one check of a PCD file's header that every reader of PCD files in
// Hestia runs before PCL sees the file: perception's load_pcd /
// pcd_viewpoint / load_pcd_field (perception/scene) and navigation's
// read_pcd (map octomap).
//
// Why: PCL 1.13's PCDReader trusts the header. readHeader() already
// allocates WIDTH x HEIGHT x (the sum of SIZE x COUNT) bytes, so a SIZE of
// 10^50 had it clear gigabytes (the fuzz target pcd); COUNT 0 makes it drop a
// field but keep its SIZE and TYPE and read the rest misaligned; a SIZE of 3
// for a float overflows the heap in fromPCLPointCloud2; a size word of a
// binary_compressed body asked for 3.9 GB. PCL also matches keys by prefix
// ("FIELDSX" is FIELDS to it) and takes the last of two WIDTH lines. So this
// check accepts only a header that PCL reads the same way it does, whose
// numbers are in range, and whose promised data the file can hold.
//
// Contract
// - Accepted: PCD v0.7 headers (VERSION optional), the lines FIELDS, SIZE,
//   TYPE, COUNT (optional: 1 each), WIDTH, HEIGHT (optional: 1), VIEWPOINT
//   (optional), POINTS, each at most once, then DATA ascii | binary |
//   binary_compressed. Comment lines start with '#'. SIZE x TYPE is one PCD
//   defines (I and U: 1, 2, 4 or 8 bytes; F: 4 or 8); COUNT 1 to 10^6;
//   WIDTH x HEIGHT == POINTS <= 10^8; a point at most 1 MiB; the points at
//   most 2 GiB in memory. The body must be able to hold what the header
//   promises: binary: POINTS points; binary_compressed: the size words fit
//   the file, the uncompressed size is POINTS points and within what LZF can
//   expand the compressed bytes to; ascii: at least one character per value.
// - Reads at most the header and the 8 size bytes of a compressed body; does
//   not decode the data (PCL does, after this check).
// - Errors: HeaderError, whose what() is "FILE:LINE:1: not a readable PCD
//   file: PROBLEM" (LINE: the header line at fault, or the last header line
//   read when something is missing). Each reader wraps it in its own error
//   type (CloudError, MapError). Nothing else is thrown except
//   std::bad_alloc.
// - Thread safety: reentrant.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hestia::perception::pcd {

class HeaderError : public std::runtime_error {
 public:
  HeaderError(const std::filesystem::path& file, int line, const std::string& problem);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  // What is wrong, without the file and line ("a COUNT of 0", ...).
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string problem_;
};

struct Field {
  std::string name;
  unsigned size = 4;   // bytes of one element: 1, 2, 4 or 8
  char type = 'F';     // 'I' signed, 'U' unsigned, 'F' floating point
  unsigned count = 1;  // elements
};

enum class Encoding { ascii, binary, binary_compressed };

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  Encoding data = Encoding::ascii;
  std::uint64_t data_offset = 0;  // bytes from the start of the file to the body
  int data_line = 0;              // the line of DATA
  // Bytes of one point: the sum of size x count (what PCL's point_step is).
  std::uint64_t point_step() const;
  // The field of that name, or nullptr.
  const Field* field(std::string_view name) const;
};

// Reads and checks the header of `file` (see the contract above). Throws
// HeaderError, also when the file cannot be opened.
Header check_header(const std::filesystem::path& file);

}  // namespace hestia::perception::pcd
