#include "split.hpp"

#include <sstream>

namespace hestia::controller {

std::vector<std::string> split(const std::string& text, char sep, bool skip_empty) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, sep);)
    if (!skip_empty || !item.empty()) parts.push_back(item);
  return parts;
}

}  // namespace hestia::controller
