// omninav: the command-line tool. It parses arguments, builds options, calls the library
// and maps exceptions to exit codes (README, "Exit codes"); nothing else.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "omninav/core/enum_names.h"
#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"
#include "omninav/io/config_io.h"
#include "omninav/io/convert.h"
#include "omninav/io/live_input.h"
#include "omninav/io/log_summary.h"
#include "omninav/io/record_source.h"
#include "omninav/io/sensor_config_io.h"
#include "omninav/nav/navigate.h"
#include "omninav/nav/navigator.h"
#include "omninav/pipeline/build.h"
#include "omninav/pipeline/egomotion.h"
#include "omninav/pipeline/log_input.h"
#include "omninav/pipeline/navigate.h"
#include "omninav/pipeline/simulate.h"
#include "omninav/sim/world_io.h"
#include "omninav/viz/nav_view.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitUsage = 64;
constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

void ThrowIfStopped() {
  if (g_stop) throw omninav::Interrupted();
}

// Progress on a terminal's stderr ("\rWHAT 12.3 s"), and a signal stops the run; the
// Progress's destructor ends the line once something was shown.
class Progress {
 public:
  Progress(bool quiet, const char* what)
      : tty_(!quiet && isatty(STDERR_FILENO)), what_(what), shown_(std::make_shared<bool>(false)) {}
  ~Progress() {
    if (*shown_) std::fprintf(stderr, "\n");
  }
  std::function<void(double)> Callback() const {
    return [tty = tty_, what = what_, shown = shown_](double t) {
      ThrowIfStopped();
      if (!tty) return;
      std::fprintf(stderr, "\r%s %.1f s", what, t);
      *shown = true;
    };
  }

 private:
  bool tty_;
  const char* what_;
  std::shared_ptr<bool> shown_;
};

int RunSimulate(const std::string& world_path, const std::string& out,
                omninav::pipeline::SimulateRunOptions options, bool quiet) {
  Progress progress(quiet, "simulated");
  options.progress = progress.Callback();
  std::fputs(omninav::pipeline::SimulateWorld(world_path, out, options).c_str(), stdout);
  return kExitOk;
}

// Says what was cleaned up after an earlier run for the same output that was killed outright.
void CleanStaleStaging(const std::string& out) {
  if (out.empty()) return;
  for (const std::string& line : omninav::io::RemoveStaleStaging(out)) {
    std::fprintf(stderr, "omninav: %s\n", line.c_str());
  }
}

// How logs are read: --skip-bad, --sensors (bags) and the configuration's input section.
omninav::io::ReadOptions ReadOptionsFor(const std::string& config_path, bool skip_bad,
                                        const std::string& sensors_path = "") {
  omninav::Config config;
  if (!config_path.empty()) config = omninav::io::LoadConfig(config_path);
  return omninav::pipeline::ReadOptionsFor(config, skip_bad, sensors_path);
}

int RunInfo(const std::string& log, const std::string& config_path, bool skip_bad,
            const std::string& sensors_path) {
  const omninav::io::ReadOptions options = ReadOptionsFor(config_path, skip_bad, sensors_path);
  auto source = omninav::io::OpenLog(log, options);
  const auto summary = omninav::io::SummarizeLog(*source);
  std::fputs(omninav::io::FormatLogSummary(summary).c_str(), stdout);
  return kExitOk;
}

int RunEgomotion(const std::string& log, const std::string& out,
                 omninav::pipeline::EgomotionRunOptions options, bool quiet) {
  Progress progress(quiet, "scan at");
  options.progress = progress.Callback();
  std::fputs(omninav::pipeline::EvaluateEgomotion(log, out, options).c_str(), stdout);
  return kExitOk;
}

struct BuildArgs {
  std::string log, out, config, sensors;
  std::optional<omninav::VisibilityMode> visibility;
  omninav::PoseSource pose = omninav::PoseSource::kSlam;
  double from = -1e300, to = 1e300;
  bool window = false, save_clouds = false, force = false, skip_bad = false, quiet = false;
};

// The progress line's estimate of the time left (none at the mapping pass's first frame).
std::string TimeLeft(const omninav::pipeline::BuildProgress& p) {
  if (p.fraction <= 0.0) return "starting";
  return std::to_string(static_cast<long>(std::lround(p.eta_s))) + " s left";
}

int RunBuild(const BuildArgs& a) {
  omninav::pipeline::BuildOptions o;
  o.config_path = a.config;
  o.sensors_path = a.sensors;
  o.pose = a.pose;
  if (a.visibility) o.visibility = *a.visibility;
  o.from_s = a.from;
  o.to_s = a.to;
  o.window = a.window;
  o.save_clouds = a.save_clouds;
  o.force = a.force;
  o.skip_bad = a.skip_bad;
  o.stop = [] { return g_stop.load(); };
  const bool tty = isatty(STDERR_FILENO);
  if (!a.quiet) {
    o.progress = [tty](const omninav::pipeline::BuildProgress& p) {
      if (tty) {
        // A bar: frames done, frames per second, time left.
        const int width = 30;
        const int filled = static_cast<int>(p.fraction * width);
        std::fprintf(stderr, "\r[%.*s%*s] %3.0f%%  %ld frames  %.0f/s  %s ", filled,
                     "##############################", width - filled, "", 100.0 * p.fraction,
                     p.frames, p.frames_per_s, TimeLeft(p).c_str());
      } else {
        std::fprintf(stderr, "build: %.0f%%, %ld frames, %.0f frames/s, %s\n", 100.0 * p.fraction,
                     p.frames, p.frames_per_s, TimeLeft(p).c_str());
      }
    };
  }
  const auto summary = omninav::pipeline::BuildMaps(a.log, a.out, o);
  if (!a.quiet && tty) std::fprintf(stderr, "\n");
  std::fputs(omninav::pipeline::FormatBuildSummary(summary).c_str(), stdout);
  if (summary.partial) {
    std::fprintf(stderr, "omninav: interrupted; the maps built so far are in %s (partial)\n",
                 a.out.c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

struct NavArgs {
  std::string world, goal, record, report, config, video, screenshot, input, sensors, start;
  std::string input_dir = ".";
  std::optional<omninav::VisibilityMode> visibility;
  omninav::PoseSource pose = omninav::PoseSource::kEgomotion;
  std::optional<omninav::egomotion::OdometryUse> odom;
  bool view = false, realtime = false, window_mode = false;
  uint64_t seed = 1;
  double time_limit = 180.0;
  bool force = false, quiet = false;
};

Eigen::Vector2d ParsePoint(const std::string& text, const char* what) {
  double x = 0, y = 0;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> x >> comma >> y) || comma != ',') {
    throw omninav::InputError(what, "'" + text + "' is not X,Y");
  }
  return {x, y};
}

// The options both modes share: configuration, visibility, pose source.
omninav::nav::NavOptions NavOptionsFrom(const NavArgs& a) {
  omninav::Config config;
  if (!a.config.empty()) config = omninav::io::LoadConfig(a.config);
  omninav::nav::NavOptions o = omninav::nav::NavOptionsFrom(config);
  if (a.visibility) o.mapping.visibility = *a.visibility;
  o.window_mode = a.window_mode;
  o.pose = a.pose;
  if (a.odom) o.egomotion.odometry = *a.odom;
  return o;
}

// Live mode: log v1 records in (stdin or a file/FIFO), "CMD t v omega" lines out after each
// LRF scan (docs/formats.md, "Live protocol").
int RunLive(const NavArgs& a) {
  if (a.goal.empty()) throw omninav::InputError("--goal", "live mode needs --goal X,Y");
  if (a.pose == omninav::PoseSource::kTruth) {
    throw omninav::InputError("--pose", "live mode has no truth");
  }
  omninav::nav::NavOptions o = NavOptionsFrom(a);
  o.goal = ParsePoint(a.goal, "--goal");
  omninav::SensorConfig sensors;
  if (!a.sensors.empty()) sensors = omninav::io::LoadSensorConfig(a.sensors);
  omninav::Pose2 start;
  if (!a.start.empty()) {
    double x = 0, y = 0, th = 0;
    char c1 = 0, c2 = 0;
    std::istringstream in(a.start);
    if (!(in >> x >> c1 >> y >> c2 >> th) || c1 != ',' || c2 != ',') {
      throw omninav::InputError("--start", "'" + a.start + "' is not X,Y,THETA");
    }
    start = omninav::Pose2(x, y, th);
  }
  std::ifstream file;
  if (a.input != "-") {
    file.open(a.input);
    if (!file) throw omninav::IoError(a.input, "cannot open for reading");
  }
  std::istream& in = a.input == "-" ? std::cin : file;
  omninav::io::LiveInput live(in, sensors, a.input_dir, a.input == "-" ? "stdin" : a.input,
                              ReadOptionsFor(a.config, false).clock);
  const auto live_run = omninav::pipeline::NavigateLive(
      live, sensors, o, start,
      [](double t, const omninav::planning::Command& c) {
        std::printf("CMD %.6f %.4f %.4f\n", t, c.v_mps, c.omega_radps);
        std::fflush(stdout);
      },
      ThrowIfStopped);
  if (!a.quiet) {
    std::fprintf(stderr,
                 "live: %ld cycles, estimate (%.2f, %.2f), %.2f m from the goal%s; %ld movers "
                 "tracked, %ld cycles slowed by one\n",
                 live_run.cycles, live_run.end.x, live_run.end.y, live_run.to_goal_m,
                 live_run.unreachable ? " (reported unreachable)" : "", live_run.movers,
                 live_run.cycles_slowed_by_mover);
  }
  return kExitOk;
}

int RunNavigate(const NavArgs& a) {
  if (!a.input.empty()) return RunLive(a);
  if (a.world.empty()) throw omninav::InputError("--world", "give --world WORLD (or --input)");
  const omninav::sim::World world = omninav::sim::LoadWorld(a.world);
  omninav::nav::NavOptions o = NavOptionsFrom(a);
  o.seed = a.seed;
  o.simulator.seed = a.seed;
  o.time_limit_s = a.time_limit;
  if (!a.goal.empty()) {
    o.goal = ParsePoint(a.goal, "--goal");
  } else if (world.goal) {
    o.goal = *world.goal;
  } else {
    throw omninav::InputError(a.world, "the world has no robot.goal; give --goal X,Y");
  }
  o.record_dir = a.record;
  o.overwrite = a.force;
  o.realtime = a.realtime;
  auto progress = std::make_unique<Progress>(a.quiet, "simulated");
  o.progress = progress->Callback();
  std::unique_ptr<omninav::viz::NavView> view;
  if (a.view || !a.video.empty() || !a.screenshot.empty()) {
    view = std::make_unique<omninav::viz::NavView>(a.view, a.video);
    o.on_cycle = [&view](const omninav::nav::CycleView& c) {
      view->Frame(*c.map, c.window, c.world_T_robot, c.path, c.goal, c.v_mps, c.omega_radps,
                  c.time_s);
    };
  }
  omninav::SensorConfig sensors;
  const auto r = omninav::nav::Navigate(world, sensors, o);
  if (view && !a.screenshot.empty()) view->SaveLast(a.screenshot);
  progress.reset();  // ends the progress line
  char walkers[128] = "";
  if (!world.walkers.empty()) {
    std::snprintf(walkers, sizeof(walkers),
                  ", to walkers %.3f m (%ld movers tracked, %ld cycles slowed)",
                  r.min_walker_clearance_m.value_or(0.0), r.movers, r.cycles_slowed_by_mover);
  }
  std::printf(
      "%s: %s after %.1f s, path %.2f m, minimum clearance %.3f m%s, %ld cycles "
      "(median %.2f ms)\n",
      world.name.c_str(), omninav::NameOf(r.outcome), r.time_s, r.path_length_m, r.min_clearance_m,
      walkers, r.cycles, omninav::pipeline::MedianCycleMs(r));
  if (!a.report.empty()) {
    omninav::io::WriteFileAtomic(a.report,
                                 omninav::pipeline::NavigateReport(world.name, a.seed, o, r));
  }
  return r.outcome == omninav::nav::NavOutcome::kReached ? kExitOk : 3;
}

// An option naming one value of an enum by its names (core/enum_names.h), all of them or
// those in `only`: the name in, the enum out; anything else is a usage error that lists them.
template <typename E>
CLI::Validator Choices(std::vector<E> only = {}) {
  std::map<std::string, E> names;
  std::string list;
  for (const auto& [value, name] : omninav::NamesOf<E>().entries()) {
    if (!only.empty() && std::find(only.begin(), only.end(), value) == only.end()) continue;
    names.emplace(name, value);
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  CLI::Validator v(
      [names, list](std::string& text) -> std::string {
        const auto it = names.find(text);
        if (it == names.end()) return "'" + text + "' is not one of " + list;
        text = std::to_string(static_cast<int>(it->second));
        return {};
      },
      "{" + list + "}");
  return v;
}

// An option that sets `*value` to one of an enum's values, named as Choices() says.
template <typename E>
CLI::Option* AddEnum(CLI::App* app, const std::string& flag, std::optional<E>* value,
                     const std::string& help, std::vector<E> only = {}) {
  return app
      ->add_option_function<E>(
          flag, [value](const E& v) { *value = v; }, help)
      ->transform(Choices<E>(std::move(only)));
}

// --odom: none, fuse or fill, over the configuration's egomotion.odometry.
const std::vector<omninav::egomotion::OdometryUse> kOdometryChoices{
    omninav::egomotion::OdometryUse::kNone, omninav::egomotion::OdometryUse::kFuse,
    omninav::egomotion::OdometryUse::kFill};

// --pose and --visibility, as `build` and `navigate` share them; `build` also has slam (its
// default: the online ego-motion optimised over a pose graph with loop closures).
void AddPoseAndVisibility(CLI::App* app, omninav::PoseSource* pose,
                          std::optional<omninav::VisibilityMode>* visibility, bool offline) {
  using omninav::PoseSource;
  std::vector<PoseSource> sources{PoseSource::kEgomotion, PoseSource::kOdometry,
                                  PoseSource::kTruth};
  if (offline) sources.push_back(PoseSource::kSlam);
  app->add_option("--pose", *pose,
                  offline ? "slam (default: ego-motion + pose graph with loop closures), "
                            "egomotion (online only), odometry or truth"
                          : "egomotion (default), odometry or truth")
      ->transform(Choices(sources));
  AddEnum(app, "--visibility", visibility, "off, ray or cell (default: config)");
}

}  // namespace

int main(int argc, char** argv) {
  // First of all: a signal from here on stops the run cleanly (exit 130).
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  CLI::App app{"omninav: 3D-aware navigation maps from omnidirectional stereo and a 2D laser"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "omninav 0.1.0");

  std::string world_path, out;
  omninav::pipeline::SimulateRunOptions sim_options;
  bool quiet = false;
  CLI::App* simulate = app.add_subcommand("simulate", "Record a simulated log v1 from a world");
  simulate->add_option("world", world_path, "World YAML (docs/formats.md)")->required();
  simulate->add_option("-o,--output", out, "Log directory to create")->required();
  simulate->add_option_function<uint64_t>(
      "--seed", [&](const uint64_t& seed) { sim_options.seed = seed; }, "Random seed (default 1)");
  simulate->add_option("--config", sim_options.config_path,
                       "Configuration YAML (simulator section)");
  simulate->add_option("--sensors", sim_options.sensors_path,
                       "sensors.yaml to simulate (default: built in)");
  simulate->add_flag("--no-noise", sim_options.no_noise, "Exact sensors and odometry");
  AddEnum(simulate, "--stereo", &sim_options.stereo,
          "disparity: disparity images from the noise model; images: rendered "
          "image pairs, matched by build (default: the configuration's)");
  simulate
      ->add_option("--fault", sim_options.faults,
                   "Inject a sensor fault (repeatable): lrf-dropout, stereo-blackout, "
                   "stuck-wheel, jitter (preset values; others: --config simulator.faults)")
      ->check(CLI::IsMember({"lrf-dropout", "stereo-blackout", "stuck-wheel", "jitter"}));
  simulate->add_flag("--force", sim_options.force, "Replace the output directory if it exists");
  simulate->add_flag("-q,--quiet", quiet, "No progress on stderr");

  std::string log, info_config, info_sensors;
  bool skip_bad = false;
  CLI::App* info = app.add_subcommand("info", "Print what a log holds");
  info->add_option("log", log, "Log v1 directory, ROS bag or Carmen log")->required();
  info->add_option("--config", info_config, "Configuration YAML (input section: clocks, bag)");
  info->add_option("--sensors", info_sensors, "sensors.yaml of a bag (default: beside it)");
  info->add_flag("--skip-bad", skip_bad, "Skip bad records (counted) instead of stopping");

  std::string conv_in, conv_out, conv_config, conv_sensors;
  bool conv_force = false;
  CLI::App* convert = app.add_subcommand(
      "convert", "Write a log as a ROS 1 bag (OUT ends in .bag) or as a log v1 directory");
  convert->add_option("log", conv_in, "Log v1 directory, ROS bag or Carmen log")->required();
  convert->add_option("-o,--output", conv_out, "OUT.bag, or a log v1 directory")->required();
  convert->add_option("--config", conv_config, "Configuration YAML (input section: clocks, bag)");
  convert->add_option("--sensors", conv_sensors, "sensors.yaml of a bag (default: beside it)");
  convert->add_flag("--force", conv_force, "Replace OUT if it exists");

  std::string ego_log, ego_out;
  omninav::pipeline::EgomotionRunOptions ego_options;
  bool ego_quiet = false, no_baselines = false;
  CLI::App* ego =
      app.add_subcommand("egomotion", "Scan-to-scan ego-motion from the LRF, evaluated");
  ego->add_option("log", ego_log, "Log v1 directory, ROS bag or Carmen log")->required();
  ego->add_option("-o,--output", ego_out, "Directory to create")->required();
  ego->add_option("--config", ego_options.config_path,
                  "Configuration YAML (egomotion; input section: clocks)");
  AddEnum(ego, "--method", &ego_options.method,
          "features, icp or hybrid (default: the configuration's egomotion.method)");
  AddEnum(ego, "--odom", &ego_options.odometry,
          "Odometry: none (the paper's), fuse, or fill (only along a direction the scans "
          "leave free); default: the configuration's egomotion.odometry, auto: none",
          kOdometryChoices);
  ego->add_flag("--no-baselines", no_baselines, "Skip the PCL ICP baselines (half the time)");
  ego->add_flag("--force", ego_options.force, "Replace the output directory if it exists");
  ego->add_flag("--skip-bad", ego_options.skip_bad,
                "Skip bad records (counted) instead of stopping");
  ego->add_flag("-q,--quiet", ego_quiet, "No progress on stderr");

  BuildArgs build_args;
  CLI::App* build =
      app.add_subcommand("build", "Maps from a log: OctoMap, PCD, map_server, pictures");
  build->add_option("log", build_args.log, "Log v1 directory, ROS bag or Carmen log")->required();
  build->add_option("-o,--output", build_args.out, "Directory to create")->required();
  build->add_option("--config", build_args.config, "Configuration YAML (mapping section)");
  build->add_option("--sensors", build_args.sensors, "sensors.yaml of a bag (default: beside it)");
  AddPoseAndVisibility(build, &build_args.pose, &build_args.visibility, true);
  build->add_option("--from", build_args.from, "Map records from this time (s)");
  build->add_option("--to", build_args.to, "Map records up to this time (s)");
  build->add_flag("--window", build_args.window, "Export the final 200x200 robot window only");
  build->add_flag("--save-clouds", build_args.save_clouds,
                  "Also write each stereo frame's cloud (world frame) under OUT/clouds/");
  build->add_flag("--force", build_args.force, "Replace the output directory if it exists");
  build->add_flag("--skip-bad", build_args.skip_bad, "Skip bad records (counted in the report)");
  build->add_flag("-q,--quiet", build_args.quiet, "No progress on stderr");

  NavArgs nav_args;
  CLI::App* navigate = app.add_subcommand(
      "navigate", "Closed loop in a simulated world: map, ego-motion, plan, drive to the goal");
  navigate->add_option("--world", nav_args.world, "World YAML (simulated closed loop)");
  navigate->add_option("--input", nav_args.input,
                       "Live: read log v1 records from - (stdin) or a file/FIFO, write CMD lines");
  navigate->add_option("--input-dir", nav_args.input_dir,
                       "Live: where STEREO paths are relative to");
  navigate->add_option("--sensors", nav_args.sensors, "Live: sensors.yaml (default: built in)");
  navigate->add_option("--start", nav_args.start, "Live: the start pose X,Y,THETA (default 0,0,0)");
  navigate->add_option("--goal", nav_args.goal, "X,Y (default: the world's robot.goal)");
  navigate->add_option("--seed", nav_args.seed, "Random seed (default 1)");
  AddPoseAndVisibility(navigate, &nav_args.pose, &nav_args.visibility, false);
  navigate->add_option("--config", nav_args.config, "Configuration YAML");
  navigate->add_option("--time-limit", nav_args.time_limit, "Simulated seconds (default 180)");
  navigate->add_option("--record", nav_args.record, "Write the run as a log v1 directory");
  navigate->add_option("--report", nav_args.report, "Write the outcome as JSON");
  AddEnum(navigate, "--odom", &nav_args.odom,
          "Ego-motion and odometry: fuse, fill (only along a direction the scans leave "
          "free) or none (scans alone); default: the configuration's egomotion.odometry "
          "(auto: fuse)",
          kOdometryChoices);
  navigate->add_flag("--realtime", nav_args.realtime, "Run the simulation at wall-clock speed");
  navigate->add_flag("--window-mode", nav_args.window_mode,
                     "Keep only the map round the robot (memory stays flat on long runs)");
  navigate->add_flag("--view", nav_args.view, "Live window: layers, free space, robot, path, goal");
  navigate->add_option("--video", nav_args.video, "Write the live view's frames (MJPG AVI)");
  navigate->add_option("--screenshot", nav_args.screenshot, "Save the last view frame as PNG");
  navigate->add_flag("--force", nav_args.force, "Replace the --record directory if it exists");
  navigate->add_flag("-q,--quiet", nav_args.quiet, "No progress on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  try {
    if (*simulate) CleanStaleStaging(out);
    if (*build) CleanStaleStaging(build_args.out);
    if (*convert) CleanStaleStaging(conv_out);
    if (*ego) CleanStaleStaging(ego_out);
    if (*navigate) CleanStaleStaging(nav_args.record);
    if (*simulate) return RunSimulate(world_path, out, sim_options, quiet);
    if (*info) return RunInfo(log, info_config, skip_bad, info_sensors);
    if (*convert) {
      const auto r = omninav::io::ConvertLog(
          conv_in, ReadOptionsFor(conv_config, false, conv_sensors), conv_out, conv_force);
      std::printf("%ld records of the %s written to %s (%s)\n", r.records, r.from_format.c_str(),
                  conv_out.c_str(), r.to_format.c_str());
      return kExitOk;
    }
    if (*build) return RunBuild(build_args);
    if (*navigate) return RunNavigate(nav_args);
    if (*ego) {
      ego_options.baselines = !no_baselines;
      return RunEgomotion(ego_log, ego_out, ego_options, ego_quiet);
    }
  } catch (const omninav::Interrupted&) {
    std::fprintf(stderr, "\nomninav: interrupted; nothing was written\n");
    return kExitInterrupted;
  } catch (const omninav::InputError& e) {
    std::fprintf(stderr, "omninav: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const omninav::IoError& e) {
    std::fprintf(stderr, "omninav: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omninav: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitUsage;
}
