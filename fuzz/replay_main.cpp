// The replay driver: a main for a fuzz target's LLVMFuzzerTestOneInput without libFuzzer, so
// that any compiler builds it (the gcc build's tests run the seed corpora and the recorded
// findings through it; docs/RELIABILITY.md). Each argument is a file or a directory whose
// files are read in name order; each file is one input. A finding aborts the process (see
// fuzz_support.hpp), so the test fails with the target's message and the input's name.
// Files named open-* are findings not fixed yet (docs/RELIABILITY.md): skipped unless
// SUNROUTE_FUZZ_REPLAY_OPEN is set, so that the suite stays green until their owner fixes them
// and renames them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& path) {
  if (!std::filesystem::is_directory(path)) return {path};
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(path))
    if (entry.is_regular_file() && entry.path().filename().string().front() != '.')
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  const bool open_too = std::getenv("SUNROUTE_FUZZ_REPLAY_OPEN") != nullptr;
  std::size_t count = 0, skipped = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::filesystem::exists(argv[i])) continue;  // a target without regressions yet
    for (const std::filesystem::path& file : inputs_of(argv[i])) {
      if (!open_too && file.filename().string().starts_with("open-")) {
        ++skipped;
        continue;
      }
      std::ifstream in(file, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "cannot read %s\n", file.c_str());
        return 1;
      }
      const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      std::fprintf(stderr, "%s\n", file.c_str());
      std::fflush(stderr);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++count;
    }
  }
  std::printf("%zu inputs replayed without a finding (%zu open findings skipped)\n", count,
              skipped);
  return 0;
}
