#include "hestia/kb/resources.hpp"

#include <cstdlib>
#include <fstream>
#include <map>

#include "hestia/kb/engine.hpp"

namespace hestia::kb {
namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = "hestia-resources.txt";

bool has_rules(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "prolog" / "hestia.pl", ec);
}

// The build tree's hestia-resources.txt: every key must be there, as an
// absolute path, so a half-written or hand-edited file is reported, not
// half used.
Resources read_marker(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot be read; re-run cmake to write it again");
  std::map<std::string, fs::path> paths;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    const fs::path value = eq == std::string::npos ? fs::path() : fs::path(line.substr(eq + 1));
    if (eq == std::string::npos || !value.is_absolute())
      throw Error(file.string() + ":" + std::to_string(n) + ": expected key=/absolute/path, found '" + line +
                  "'; re-run cmake to write the file again");
    paths[line.substr(0, eq)] = value;
  }
  Resources r;
  const std::pair<const char*, fs::path*> keys[] = {
      {"rules", &r.rules}, {"rules_state", &r.rules_state}, {"facts", &r.facts}, {"examples", &r.examples}};
  for (const auto& [key, out] : keys) {
    const auto it = paths.find(key);
    if (it == paths.end())
      throw Error(file.string() + ": no '" + key + "=' line; re-run cmake to write the file again");
    *out = it->second;
  }
  // Optional: a marker written before the cohort or the face net existed
  // has no such line.
  if (const auto it = paths.find("people_cohort"); it != paths.end()) r.people_cohort = it->second;
  if (const auto it = paths.find("people_model"); it != paths.end()) r.people_model = it->second;
  r.origin = "the build tree (" + file.string() + ")";
  return r;
}

}  // namespace

Resources installed_layout(const fs::path& dir, std::string origin) {
  return {dir / "prolog",           dir / "hestia-rules.prc",     dir / "facts", dir / "examples",
          dir / "people" / "cohort", dir / "people" / "model", std::move(origin)};
}

Resources find_resources(const fs::path& exe, const std::string& data_dir) {
  if (!data_dir.empty()) {
    if (!has_rules(data_dir))
      throw Error("HESTIA_DATA_DIR=" + data_dir + " has no prolog/hestia.pl; point it at the share/hestia " +
                  "folder of an installed Hestia, or unset it");
    return installed_layout(data_dir, "$HESTIA_DATA_DIR");
  }
  const fs::path bin = exe.parent_path();
  const fs::path installed = (bin / ".." / "share" / "hestia").lexically_normal();
  if (has_rules(installed)) return installed_layout(installed, "installed beside " + exe.string());
  std::error_code ec;
  for (fs::path d = bin; !d.empty(); d = d.parent_path()) {
    if (fs::is_regular_file(d / kMarker, ec)) return read_marker(d / kMarker);
    if (d == d.root_path()) break;
  }
  throw Error("Hestia's data files (rule modules, houses) not found for " + exe.string() + ": no " +
              installed.string() + "/prolog/hestia.pl and no " + kMarker + " in " + bin.string() +
              " or above; install Hestia (cmake --install) or set HESTIA_DATA_DIR to its share/hestia folder");
}

const Resources& resources() {
  static const Resources found = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw Error("cannot read /proc/self/exe (" + ec.message() + "); set HESTIA_DATA_DIR");
    const char* env = std::getenv("HESTIA_DATA_DIR");
    return find_resources(exe, env ? env : "");
  }();
  return found;
}

}  // namespace hestia::kb
