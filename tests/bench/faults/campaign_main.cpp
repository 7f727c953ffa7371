// pointing-fault-campaign: flies every fault of the catalog (fault_catalog.cpp) through the real
// pointingd on the bench, one short flight each, after one calibration made once and loaded by
// every flight; prints one table and, last, one JSON list with one entry per fault
// (tests/bench/README.md, "The fault campaign"). Exit 0 only if every fault passed.
//
// usage: pointing-fault-campaign [--out DIR] [--seed N] [--daemon PATH] [--long] [--jobs N]
//                                [--only NAME[,NAME...]]
//   --long  full-length GPS outages (5 min without a fix at start, 10 min lost at float)
//   --jobs  flights at once (default 2); a fault that loads the whole machine flies alone
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "daemon/common/mono_clock.hpp"
#include "tests/bench/faults/fault_catalog.hpp"
#include "tests/bench/host/bench_run.hpp"
#include "tests/bench/host/daemon_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace pointing::bench;
using namespace pointing::bench::faults;

// As pointing-bench (bench_main.cpp): the fakes answer in device time, so the campaign's threads run
// SCHED_FIFO below the daemon's loop (80); the daemon children start as ordinary processes.
constexpr int kFakeDevicePriority = 70;
// The flights' float: below the receiver's 18 km limit, so the GPS faults have a fix to lose.
constexpr double kFloatHeightM = 15'000.0;
constexpr double kDaemonStopOnSignalS = 3.0;

fs::path self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// The flights' overlay on config/bench.toml: the site, the WMM file and the target, as
// pointing-bench writes them for its sides.
void write_overlay(const fs::path& path, const Scenario& sc, const fs::path& source_dir) {
  std::ofstream f(path);
  f << "# Written by pointing-fault-campaign for its flights.\n[daemon]\nalgorithms = \"ours\"\n";
  f << fmt::format("\n[site]\nlat_deg = {:.6f}\nlon_deg = {:.6f}\nheight_m = {:.1f}\n",
                   sc.track.launch_lat_deg, sc.track.launch_lon_deg, sc.track.start_height_m);
  f << "\n[sky]\nwmm_file = \"" << (source_dir / "daemon/sky/data/WMM2025.COF").string() << "\"\n";
  f << "\n[[plan.observation]]\nname = \"" << sc.target_name << "\"\nbody = \"" << body_name(sc.target.body)
    << "\"\n";
}

std::string opt_s(const std::optional<double>& v, const char* fmt_spec = "{:.1f}") {
  return v ? fmt::format(fmt::runtime(fmt_spec), *v) : std::string("-");
}

nlohmann::ordered_json to_json(const FaultResult& r) {
  auto num = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
  };
  return {{"scenario", r.scenario},
          {"group", r.group},
          {"pass", r.pass},
          {"expected_mode", r.expected_mode},
          {"observed_mode", r.observed_mode},
          {"detect_s", num(r.detect_s)},
          {"recover_s", num(r.recover_s)},
          {"error_during_max_deg", num(r.error_during_max_deg)},
          {"error_after_rms_deg", num(r.error_after_rms_deg)},
          {"status_field", r.status_field},
          {"telemetry_event",
           r.telemetry_event.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.telemetry_event)},
          {"flight_s", r.flight_s},
          {"loop", r.loop},
          {"why", r.why.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.why)}};
}

std::string table(const std::vector<FaultResult>& results) {
  std::string t = fmt::format("{:<24} {:<4} {:>8} {:>9} {:>10} {:>9}  {:<34} {}\n", "fault", "pass",
                              "detect_s", "recover_s", "during_deg", "after_deg", "observed", "named by");
  for (const FaultResult& r : results) {
    t +=
        fmt::format("{:<24} {:<4} {:>8} {:>9} {:>10} {:>9}  {:<34} {}{}\n", r.scenario, r.pass ? "yes" : "NO",
                    opt_s(r.detect_s), opt_s(r.recover_s), opt_s(r.error_during_max_deg, "{:.2f}"),
                    opt_s(r.error_after_rms_deg, "{:.3f}"), r.observed_mode.substr(0, 34),
                    r.status_field + (r.telemetry_event.empty() ? "" : " / " + r.telemetry_event),
                    r.why.empty() ? "" : "  (" + r.why + ")");
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  stop_daemons_on_termination_signals(kDaemonStopOnSignalS);
  fs::path out = "fault-campaign";
  std::uint64_t seed = 1;
  std::string daemon = (self_dir() / "pointingd").string();
  CatalogOptions catalog_options;
  int jobs = 2;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--out")
        out = value();
      else if (a == "--seed")
        seed = std::stoull(value());
      else if (a == "--daemon")
        daemon = fs::absolute(value()).string();
      else if (a == "--long")
        catalog_options.long_outages = true;
      else if (a == "--jobs")
        jobs = std::max(1, std::stoi(value()));
      else if (a == "--only")
        only = split(value());
      else
        throw std::invalid_argument("unknown argument " + a);
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "pointing-fault-campaign: %s\nusage: pointing-fault-campaign [--out DIR] [--seed N] "
                   "[--daemon PATH] [--long] [--jobs N] [--only NAME,...]\n",
                   e.what());
      return 2;
    }
  }
  const auto t_start = std::chrono::steady_clock::now();
  const fs::path source_dir = POINTING_BENCH_SOURCE_DIR;
  out = fs::absolute(out);
  fs::create_directories(out);
  sched_param sp{};
  sp.sched_priority = kFakeDevicePriority;
  if (::sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &sp) != 0)
    std::fprintf(stderr, "pointing-fault-campaign: fake devices at normal priority (%s)\n",
                 std::strerror(errno));

  auto geomag = GeomagModel::load((source_dir / "tests/bench/world/data/WMM2025.COF").string());
  if (!geomag) {
    std::fprintf(stderr, "pointing-fault-campaign: %s\n", geomag.error().c_str());
    return 1;
  }
  const WorldParams world = draw_world_params(seed, {});
  auto flight = make_scenario("float", seed, 0.0);
  if (!flight) return 1;
  flight->track.start_height_m = kFloatHeightM;
  flight->track.ceiling_m = kFloatHeightM;
  const fs::path overlay = out / "campaign.toml";
  write_overlay(overlay, *flight, source_dir);

  std::vector<FaultSpec> catalog = fault_catalog(catalog_options);
  if (!only.empty()) {
    std::erase_if(catalog, [&](const FaultSpec& f) {
      return std::find(only.begin(), only.end(), f.name) == only.end();
    });
  }

  // The unit's calibration, once: the bench's pre-flight phase (accelerometer six positions, the
  // magnetometer turn) on the launch pad; every flight then starts with its files in state/.
  const fs::path calibration = out / "calibration";
  fs::remove_all(calibration);
  {
    auto ground = make_scenario("ground", seed, 1.0);
    SideOptions so;
    so.scenario = *ground;
    so.seed = seed;
    so.world = world;
    so.out_dir = out / "calibration-flight";
    so.daemon_path = daemon;
    so.config_files = {(source_dir / "config/bench.toml").string()};
    so.unit_dir = out / "calibration-unit";
    fs::remove_all(so.unit_dir);
    std::fprintf(stderr, "pointing-fault-campaign: calibrating the unit once ...\n");
    const SideReport cal = run_side(so, *geomag);
    fs::create_directories(calibration);
    for (const char* file : {"accel_calibration.json", "mag_calibration.json"}) {
      const fs::path f = so.out_dir / "state" / file;
      if (fs::exists(f)) fs::copy_file(f, calibration / file);
    }
    std::fprintf(stderr, "pointing-fault-campaign: accelerometer %s; magnetometer %s\n",
                 cal.accel_calibration.value_or("not run").c_str(),
                 cal.calibration_result.value_or("not run").c_str());
  }

  std::vector<FaultResult> results(catalog.size());
  auto fly = [&](std::size_t i) {
    FlightOptions fo;
    fo.out_dir = out / catalog[i].name;
    fo.daemon_path = daemon;
    fo.config_files = {(source_dir / "config/bench.toml").string(), overlay.string()};
    fo.calibration_dir = calibration;
    fo.scenario = *flight;
    fo.seed = seed;
    fo.world = world;
    std::fprintf(stderr, "pointing-fault-campaign: %s ...\n", catalog[i].name.c_str());
    try {
      results[i] = fly_fault(catalog[i], fo, *geomag);
    } catch (const std::exception& e) {
      results[i].scenario = catalog[i].name;
      results[i].group = catalog[i].group;
      results[i].expected_mode = catalog[i].expected_mode;
      results[i].status_field = catalog[i].status_field;
      results[i].why = std::string("flight failed: ") + e.what();
    }
    std::fprintf(stderr, "pointing-fault-campaign: %s: %s%s\n", catalog[i].name.c_str(),
                 results[i].pass ? "pass" : "FAIL",
                 results[i].why.empty() ? "" : (" — " + results[i].why).c_str());
  };
  // Faults that load the whole machine first, alone; then the rest, `jobs` at a time. Each flight
  // runs on its own thread, which lives as long as the flight (its daemon's parent-death signal
  // follows that thread).
  for (std::size_t i = 0; i < catalog.size(); ++i) {
    if (catalog[i].exclusive) std::thread(fly, i).join();
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w) {
    workers.emplace_back([&] {
      for (std::size_t i = next++; i < catalog.size(); i = next++) {
        if (!catalog[i].exclusive) fly(i);
      }
    });
  }
  for (auto& t : workers) t.join();

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const FaultResult& r : results) list.push_back(to_json(r));
  std::ofstream(out / "faults.json") << list.dump(2) << "\n";
  const auto passed =
      std::count_if(results.begin(), results.end(), [](const FaultResult& r) { return r.pass; });
  std::string text = table(results);
  text += fmt::format("{} of {} faults passed; campaign wall time {:.0f} s ({} flights at once)\n", passed,
                      results.size(), wall_s, jobs);
  std::ofstream(out / "faults.txt") << text;
  std::cout << text << list.dump() << std::endl;
  return passed == static_cast<long>(results.size()) ? 0 : 1;
}
