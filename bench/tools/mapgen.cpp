// gr1x_mapgen — writes a generated building (bench/building_map.hpp) as an
// LTLMoP .regions file, and optionally the mailbot mission on it as a .spec:
//
//   build/gr1x_mapgen 1000 > building.regions             # 1000 regions, seed 1
//   build/gr1x_mapgen 1000 --seed 7 -o b.regions --spec b.spec [--memory]
//   build/gr1x run b.spec                                 # the spec names b.regions
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "building_map.hpp"
#include "gr1x/error.hpp"
#include "growth.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "gr1x_mapgen: %s\n"
               "usage: gr1x_mapgen REGIONS [--seed S] [-o FILE.regions] [--spec FILE.spec [--memory]]\n"
               "  REGIONS from 2 to 1000000; the same (REGIONS, seed) always gives the same map.\n"
               "  --spec writes the mailbot mission on the map (needs -o: the spec names the region file);\n"
               "  --memory adds its \"carrying letter i\" slots.\n",
               why);
  return 2;
}

bool number(const char* text, unsigned long long& out) {
  char* end = nullptr;
  out = std::strtoull(text, &end, 10);
  return *text && !*end;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("expected the number of regions");
  unsigned long long regions = 0, seed = 1;
  if (!number(argv[1], regions)) return usage("REGIONS must be a whole number");
  std::string out, spec;
  bool memory = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      if (!number(argv[++i], seed)) return usage("--seed needs a whole number");
    } else if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--spec" && i + 1 < argc) {
      spec = argv[++i];
    } else if (a == "--memory") {
      memory = true;
    } else {
      return usage(("unknown argument " + a).c_str());
    }
  }
  if (!spec.empty() && out.empty()) return usage("--spec needs -o FILE.regions");
  try {
    const auto map = gr1x::bench::make_building_map({static_cast<std::size_t>(regions), seed});
    const std::string text = gr1x::bench::to_regions_text(map);
    if (out.empty()) {
      std::cout << text;
    } else {
      std::ofstream(out) << text;
    }
    if (!spec.empty()) {
      const std::string relative =
          std::filesystem::relative(std::filesystem::absolute(out), std::filesystem::absolute(spec).parent_path())
              .string();
      std::ofstream(spec) << gr1x::bench::mailbot_spec_file(map, {memory, 3}, relative);
    }
  } catch (const gr1x::Error& e) {
    std::fprintf(stderr, "gr1x_mapgen: %s\n", e.what());
    return 2;
  }
  return 0;
}
