// Another project's program over an installed Hestia: it opens the
// knowledge base on the bundled default house, asks the rules for a route,
// and reads the example house's occupancy map through hestia::navigation.
// Prints
//   house <path of the default house>
//   route kitchen -> bedroom cost <N>: kitchen door_one ... bedroom
//   map <cols>x<rows> cells
// and exits 0; on any error it prints it and exits 1.
#include <iostream>

#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/resources.hpp"
#include "hestia/navigation/map.hpp"

int main() {
  try {
    hestia::kb::KnowledgeBase kb(hestia::kb::KnowledgeBase::Options{});  // the default house, no state file
    std::cout << "house " << hestia::kb::Engine::default_house().string() << "\n";
    const auto s = kb.engine().first("route(kitchen, bedroom, route(Nodes, _, _, Cost))");
    if (!s) {
      std::cerr << "no route from kitchen to bedroom\n";
      return 1;
    }
    std::cout << "route kitchen -> bedroom cost " << s->get<std::int64_t>("Cost") << ":";
    for (const auto& n : s->get<std::vector<std::string>>("Nodes")) std::cout << " " << n;
    std::cout << "\n";
    const auto map = hestia::navigation::load_map_yaml(hestia::kb::resources().examples / "aws_small_house" / "map.yaml");
    std::cout << "map " << map.cols() << "x" << map.rows() << " cells\n";
  } catch (const std::exception& e) {
    std::cerr << "hestia-consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
