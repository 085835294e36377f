// Corpus replay for builds without libFuzzer (the normal gcc build): runs the target over every
// file named on the command line or found (recursively) in a named folder, in sorted order, and
// prints how many inputs it ran. A broken invariant aborts (FFRS_FUZZ_CHECK), so a failing input
// fails the ctest; the name of the input being run is printed first. Files named accept_* must
// be accepted by the code under test and reject_* rejected (ffrs::fuzz::record), so that the
// seeds keep exercising the paths they were written for.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_common.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  for (int a = 1; a < argc; ++a) {
    std::error_code ec;
    const fs::path p(argv[a]);
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p, ec))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else if (fs::is_regular_file(p, ec)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "replay: no such file or folder: %s\n", argv[a]);
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs (usage: %s FILE_OR_FOLDER...)\n", argv[0]);
    return 2;
  }
  int wrong = 0;
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", p.c_str(), bytes.size());
    ffrs::fuzz::last_outcome() = ffrs::fuzz::Outcome::kUnset;
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const std::string name = p.filename().string();
    const auto got = ffrs::fuzz::last_outcome();
    const char* want = name.rfind("accept_", 0) == 0   ? "accepted"
                       : name.rfind("reject_", 0) == 0 ? "rejected"
                                                       : nullptr;
    if (want != nullptr) {
      const char* seen = got == ffrs::fuzz::Outcome::kAccepted   ? "accepted"
                         : got == ffrs::fuzz::Outcome::kRejected ? "rejected"
                                                                 : "not recorded";
      if (std::string(want) != seen) {
        std::fprintf(stderr, "replay: %s: expected %s, got %s\n", p.c_str(), want, seen);
        ++wrong;
      }
    }
  }
  if (wrong > 0) {
    std::fprintf(stderr, "replay: %d of %zu inputs gave an unexpected outcome\n", wrong,
                 inputs.size());
    return 1;
  }
  std::printf("replay: %zu inputs ran without a failure\n", inputs.size());
  return 0;
}
