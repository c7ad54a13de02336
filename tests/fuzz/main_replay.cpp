// The replay driver of a fuzz target, for builds without libFuzzer: runs
// hestia_fuzz_one once on every file named, or on every file inside the
// folders named (seed corpora and tests/fuzz/regressions). A ctest entry per
// target (fuzz.replay.<name>) runs it, so every input that once crashed is
// part of the regular suite. Exit 0 when every input ran; an input that
// breaks a promise aborts, as under the fuzzer.
//
// `--passes N` (first) runs them all N times and prints the resident size
// after each pass: memory that grows from pass to pass is held by the
// readers (the fuzzer's own growth, its corpus and ASan's quarantine, is not
// in this build). docs/fuzzing.md, "Memory of a long run".
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

namespace {

long resident_kb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  int passes = 0;
  int first = 1;
  if (argc > 2 && std::string(argv[1]) == "--passes") {
    passes = std::atoi(argv[2]);
    first = 3;
    if (passes < 1) {
      std::cerr << "replay: --passes takes a number of passes, 1 or more\n";
      return 2;
    }
  }
  std::vector<std::filesystem::path> inputs;
  for (int i = first; i < argc; ++i) {
    const std::filesystem::path p = argv[i];
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(p))
        if (entry.is_regular_file()) inputs.push_back(entry.path());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      inputs.push_back(p);
    } else {
      std::cerr << "replay: " << p << ": no such file or folder\n";
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::cerr << "replay: no inputs; name seed or regression folders\n";
    return 2;
  }
  if (passes > 0) {
    std::vector<std::vector<char>> all;
    for (const auto& p : inputs) {
      std::ifstream in(p, std::ios::binary);
      all.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::cout << inputs.size() << " inputs; resident " << resident_kb() << " KB before the first pass\n";
    for (int k = 1; k <= passes; ++k) {
      for (const auto& bytes : all) hestia_fuzz_one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      std::cout << "pass " << k << ": resident " << resident_kb() << " KB\n" << std::flush;
    }
    return 0;
  }
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::cerr << "replay: " << p.string() << " (" << bytes.size() << " bytes)\n";
    hestia_fuzz_one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << "replayed " << inputs.size() << " inputs\n";
  return 0;
}
