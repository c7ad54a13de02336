// Fuzz target: a map_server map (the YAML and its PGM or PNG image) through
// load_map_yaml. The first byte chooses what the rest is: even, the YAML
// (beside a small valid PGM); odd, the image (beside a valid YAML naming it,
// as a PGM or, when the byte's second bit is set, as a PNG). yaml-cpp and
// OpenCV are not instrumented: the target checks that Hestia's checks stop
// what would crash them.
#include "fuzz_support.hpp"

#include <string>

#include "hestia/navigation/map.hpp"

namespace {

constexpr char kPgm[] = "P5\n4 3\n255\n\xfe\xfe\xfe\x00\xfe\xcd\xcd\xfe\x00\x00\xfe\xfe";

}  // namespace

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  if (size == 0) return 0;
  static const fuzz::ScratchFile yaml("map.yaml"), pgm("map.pgm"), png("map.png");
  const std::uint8_t mode = data[0];
  ++data;
  --size;
  if ((mode & 1) == 0) {
    pgm.write(std::string_view(kPgm, sizeof kPgm - 1));
    yaml.write(data, size);
  } else {
    const bool as_png = (mode & 2) != 0;
    (as_png ? png : pgm).write(data, size);
    yaml.write(std::string("image: ") + (as_png ? "map.png" : "map.pgm") +
               "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }
  try {
    (void)navigation::load_map_yaml(yaml.path());
  } catch (const navigation::MapError&) {
  }
  return 0;
}
