#include "hestia/kb/engine.hpp"
#include <iostream>
int main() {
  auto& e = hestia::kb::Engine::instance();
  e.load_facts({hestia::kb::Engine::default_house()});
  for (auto& s : e.query("route(kitchen, bedroom, R)")) std::cout << s["R"].to_prolog() << "\n";
}
