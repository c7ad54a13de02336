// Fuzz target: a PCD file (ascii, binary, binary_compressed) through both
// of Hestia's readers: perception's load_pcd/pcd_viewpoint (perceive) and
// navigation's read_pcd (map octomap). PCL's reader is not instrumented:
// what this target checks is that Hestia's header checks stop the files
// that would crash it.
#include "fuzz_support.hpp"

#include "hestia/navigation/map.hpp"
#include "hestia/navigation/octomap.hpp"
#include "hestia/perception/cloud.hpp"

int hestia_fuzz_one(const std::uint8_t* data, std::size_t size) {
  using namespace hestia;
  static const fuzz::ScratchFile file("cloud.pcd");
  file.write(data, size);
  try {
    (void)perception::pcd_viewpoint(file.path());
    (void)perception::load_pcd(file.path());
  } catch (const perception::CloudError&) {
  }
  try {
    (void)navigation::read_pcd(file.path());
  } catch (const navigation::MapError&) {
  }
  return 0;
}
