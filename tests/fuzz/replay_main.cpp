// Replays fuzz inputs without libFuzzer: feeds every file under the given
// directories (or the given files) to the harness's LLVMFuzzerTestOneInput,
// so that ctest (and CI's ASan + UBSan build) runs each corpus and
// regression file through the same code the fuzzer ran. A harness aborts on
// a bug; an input slower than kSlowSeconds fails the replay (a hang found by
// the fuzzer stays fixed).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
constexpr double kSlowSeconds = 10.0;
}

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  for (int k = 1; k < argc; ++k) {
    const std::filesystem::path root = argv[k];
    if (std::filesystem::is_directory(root)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(root))
        if (entry.is_regular_file()) files.push_back(entry.path());
    } else {
      files.push_back(root);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "replay: no input files\n");
    return 1;
  }
  int slow = 0;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > kSlowSeconds) {
      std::fprintf(stderr, "replay: %s took %.1f s\n", file.c_str(), seconds);
      ++slow;
    }
  }
  std::printf("replay: %zu inputs, %d slow\n", files.size(), slow);
  return slow ? 1 : 0;
}
