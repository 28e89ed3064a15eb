// Reads the world given on the command line with an installed omninav and prints its
// object count.
#include <cstdio>

#include "omninav/sim/world_io.h"

int main(int argc, char** argv) {
  if (argc != 2) return 64;
  const omninav::sim::World world = omninav::sim::LoadWorld(argv[1]);
  std::printf("%zu objects\n", world.objects.size());
  return 0;
}
