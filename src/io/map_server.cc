#include "omninav/io/map_server.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "yaml_reader.h"

namespace fs = std::filesystem;

namespace omninav::io {

void WriteMapServer(const std::string& base, const GrayMap& map, double occupied_thresh,
                    double free_thresh) {
  std::string pgm =
      "P5\n" + std::to_string(map.width) + " " + std::to_string(map.height) + "\n255\n";
  pgm.append(map.data.begin(), map.data.end());
  WriteFileAtomic(base + ".pgm", pgm);

  std::ostringstream yaml;
  yaml.precision(10);
  yaml << "image: " << fs::path(base + ".pgm").filename().string() << "\n"
       << "resolution: " << map.resolution_m << "\n"
       << "origin: [" << map.origin_x_m << ", " << map.origin_y_m << ", 0.0]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << occupied_thresh << "\n"
       << "free_thresh: " << free_thresh << "\n"
       << "mode: trinary\n";
  WriteFileAtomic(base + ".yaml", yaml.str());
}

GrayMap ReadMapServer(const std::string& yaml_path) {
  YamlMap y(LoadYamlFile(yaml_path), yaml_path);
  for (const char* key : {"image", "resolution", "origin"}) y.Require(key);
  GrayMap map;
  std::string image;
  y.Get("image", &image);
  y.Get("resolution", &map.resolution_m);
  std::vector<double> origin;
  y.GetVector("origin", 3, &origin);
  map.origin_x_m = origin[0];
  map.origin_y_m = origin[1];

  const std::string pgm_path = (fs::path(yaml_path).parent_path() / image).string();
  std::ifstream in(pgm_path, std::ios::binary);
  if (!in) throw IoError(pgm_path, "cannot open");
  std::string magic;
  int maxval = 0;
  in >> magic >> map.width >> map.height >> maxval;
  if (magic != "P5" || map.width <= 0 || map.height <= 0 || maxval != 255) {
    throw InputError(pgm_path, "not an 8-bit binary PGM (P5)");
  }
  in.get();
  map.data.resize(static_cast<size_t>(map.width) * map.height);
  in.read(reinterpret_cast<char*>(map.data.data()), static_cast<std::streamsize>(map.data.size()));
  if (!in) throw InputError(pgm_path, "truncated PGM");
  return map;
}

}  // namespace omninav::io
