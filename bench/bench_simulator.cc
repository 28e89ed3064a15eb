// How fast the simulator renders its sensors, against the real-time budget: a stereo
// frame and an LRF scan every 0.1 s. Run: build/bench/bench_simulator

#include <benchmark/benchmark.h>

#include "omninav/sim/ray_caster.h"
#include "omninav/sim/sensor_simulators.h"
#include "omninav/sim/world_io.h"

namespace {

const omninav::sim::World& Lab() {
  static const omninav::sim::World world =
      omninav::sim::LoadWorld(std::string(OMNINAV_SOURCE_DIR) + "/data/worlds/lab.yaml");
  return world;
}

void BM_StereoFrame(benchmark::State& state) {
  const omninav::sim::RayCaster caster(Lab());
  omninav::sim::StereoSimulator sim(caster, omninav::StereoConfig{}, omninav::SimulatorOptions{},
                                    1);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.Frame(t, omninav::Pose2(3.0, -0.5, t)));
    t += 0.1;
  }
}
BENCHMARK(BM_StereoFrame)->Unit(benchmark::kMillisecond);

void BM_LrfScan(benchmark::State& state) {
  const omninav::sim::RayCaster caster(Lab());
  omninav::sim::LrfSimulator sim(caster, omninav::LrfConfig{}, omninav::SimulatorOptions{}, 1);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.Scan(t, omninav::Pose2(3.0, -0.5, t)));
    t += 0.1;
  }
}
BENCHMARK(BM_LrfScan)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
