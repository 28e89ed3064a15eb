#pragma once

// The world benches' command line: [--seeds "1 2 3"] [--config FILE] [WORLD.yaml ...].

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/io/config_io.h"

namespace omninav::bench {

struct WorldArgs {
  std::vector<int> seeds;
  Config config;
  std::vector<std::string> worlds;  // the positional arguments
};

inline WorldArgs ParseWorldArgs(int argc, char** argv, std::vector<int> default_seeds) {
  WorldArgs a;
  a.seeds = std::move(default_seeds);
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--config") && i + 1 < argc) {
      a.config = io::LoadConfig(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc) {
      a.seeds.clear();
      std::istringstream in(argv[++i]);
      for (int s; in >> s;) a.seeds.push_back(s);
    } else {
      a.worlds.push_back(argv[i]);
    }
  }
  return a;
}

}  // namespace omninav::bench
