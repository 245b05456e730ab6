// bus_bench: speed of the lockstep runtime and real-time latency over shared memory (issue #3).
//
//   bus_bench [--end-s 20] [--repeat 3] [--plants 1 10] [--latency-samples 2000] [--rate-hz 100] [--domain 200]
//
// 1. Lockstep ticks/s of the 3-node toy loop (bus/toy_loop.h): in-process (one process,
//    InProcessBus + InProcessScheduler) vs multi-process (3 toy_node processes over DDS, this
//    process as lifecycle master). "Base ticks/s" = (run end / base step) / wall time of the run
//    (START to the last DONE for multi-process; handshake and discovery are reported apart).
// 2. Real-time one-way latency: a child process (this executable with --rt-writer) writes GridFrequency at --rate-hz, paced by
//    PeriodicLoop; this process takes each sample as soon as its listener wakes the reader and
//    records wall_recv_ns - wall_send_ns (same host, same clock). Prints p50/p99/max.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bus/in_process_bus.h"
#include "bus/lifecycle.h"
#include "bus/periodic_loop.h"
#include "bus/toy_loop.h"
#include "dds/dds_bus.h"
#include "launch/process_supervisor.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double InProcessRun(hpp::SimTime end, std::uint32_t plants) {
  hpp::InProcessBus bus(hpp::toy::ToyBusConfig(3));
  std::FILE* log = std::fopen("/dev/null", "w");
  std::vector<std::unique_ptr<hpp::toy::ToyNode>> nodes;
  hpp::InProcessScheduler sched(bus.config().base_step);
  const auto grace = std::chrono::milliseconds(1000);
  nodes.push_back(std::make_unique<hpp::toy::ToyNode>(hpp::toy::Role::kOperator, bus, log, grace));
  nodes.push_back(std::make_unique<hpp::toy::ToyNode>(hpp::toy::Role::kController, bus, log, grace, 0, plants));
  for (std::uint32_t k = 0; k < plants; ++k) {
    nodes.push_back(std::make_unique<hpp::toy::ToyNode>(hpp::toy::Role::kPlant, bus, log, grace, k, plants));
  }
  for (auto& n : nodes) sched.Add(*n, &n->gate());
  const auto t0 = Clock::now();
  sched.Run(end);
  const double s = Seconds(t0, Clock::now());
  std::fclose(log);
  return s;
}

struct MultiResult {
  double handshake_s = 0, run_s = 0;
  bool ok = false;
};

// Waits up to `timeout` for every child of `sup` to end, then stops the rest. True when each of
// the `count` children exited with 0.
bool AllExitedCleanly(hpp::ProcessSupervisor& sup, std::size_t count, std::chrono::seconds timeout) {
  const auto give_up = Clock::now() + timeout;
  std::size_t ended = 0;
  bool ok = true;
  while (ended < count && Clock::now() < give_up) {
    for (const auto& e : sup.Poll()) {
      ++ended;
      ok = ok && e.exit_code == 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  sup.StopAll();
  return ok && ended == count;
}

MultiResult MultiProcessRun(hpp::SimTime end, int domain, int index, std::uint32_t plants) {
  MultiResult r;
  const std::string partition = "bus_bench_" + std::to_string(getpid()) + "_" + std::to_string(index);
  hpp::DdsBusOptions opt;
  opt.domain_id = domain;
  opt.participant_name = "bench_master";
  opt.partitions.push_back(partition);
  hpp::DdsBus bus(hpp::toy::ToyBusConfig(3), opt);
  hpp::LifecycleMaster master(bus, hpp::toy::kMasterId);
  hpp::ProcessSupervisor sup;
  const auto t0 = Clock::now();
  std::vector<std::uint32_t> ids{1, 2};
  auto spawn = [&](const char* role, std::uint32_t key) {
    sup.Start({std::string(role) + std::to_string(key),
               {HPP_TOY_NODE_PATH, "--role", role, "--domain", std::to_string(domain), "--partition", partition,
                "--seed", "3", "--log", "/dev/null", "--key", std::to_string(key), "--plants",
                std::to_string(plants), "--grace-ms", "20000"},
               {},
               ""});
  };
  spawn("operator", 0);
  spawn("controller", 0);
  for (std::uint32_t k = 0; k < plants; ++k) {
    spawn("plant", k);
    ids.push_back(hpp::toy::MemberId(hpp::toy::Role::kPlant, k));
  }
  bool ok = master.WaitForReady(ids, std::chrono::seconds(60));
  const auto t1 = Clock::now();
  if (ok) {
    master.Start(end);
    ok = master.WaitForDone(ids, std::chrono::seconds(600));
  }
  const auto t2 = Clock::now();
  ok = AllExitedCleanly(sup, 2 + plants, std::chrono::seconds(10)) && ok;
  r.handshake_s = Seconds(t0, t1);
  r.run_s = Seconds(t1, t2);
  r.ok = ok;
  return r;
}

// A real-time DDS bus of the latency test: participant `name` in `partition` of `domain`.
std::unique_ptr<hpp::DdsBus> LatencyBus(int domain, const std::string& partition, const char* name) {
  hpp::DdsBusOptions opt;
  opt.domain_id = domain;
  opt.participant_name = name;
  opt.partitions.push_back(partition);
  hpp::BusConfig config;
  config.mode = hpp::TimeMode::kRealTime;
  return std::make_unique<hpp::DdsBus>(config, opt);
}

int LatencyWriterChild(int domain, const std::string& partition, int samples, double rate_hz) {
  const std::unique_ptr<hpp::DdsBus> bus_ptr = LatencyBus(domain, partition, "bench_rt_writer");
  hpp::DdsBus& bus = *bus_ptr;
  hpp::EndpointOptions one;
  one.min_matched = 1;
  auto w = bus.CreateWriter<hpp::msg::GridFrequency>(hpp::kTopicGridFrequency, one);
  if (!bus.WaitForMatched(std::chrono::seconds(10))) return 1;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the reader side settle
  const auto period = hpp::SimTime::FromNanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  hpp::PeriodicLoop loop({period, 1.0});
  const auto stats = loop.Run(period * samples, [&](hpp::SimTime t) {
    hpp::msg::GridFrequency m;
    m.id(1);
    m.f_hz(50.0);
    w.Write(m, t);
    return true;
  });
  bus.WaitForAcknowledgments(std::chrono::seconds(5));
  std::printf("  writer loop: %lld ticks, %lld overruns, worst start lateness %.3f ms\n",
              static_cast<long long>(stats.ticks), static_cast<long long>(stats.overruns),
              static_cast<double>(stats.max_start_late_ns) * 1e-6);
  std::fflush(stdout);
  return 0;
}

void LatencyBench(int domain, int samples, double rate_hz) {
  const std::string partition = "bus_bench_rt_" + std::to_string(getpid());
  std::fflush(stdout);
  // The writer is this executable again, in writer mode (a fresh process, no inherited DDS state).
  hpp::ProcessSupervisor sup;
  sup.Start({"rt_writer",
             {"/proc/self/exe", "--rt-writer", "--domain", std::to_string(domain), "--partition", partition,
              "--latency-samples", std::to_string(samples), "--rate-hz", std::to_string(rate_hz)},
             {},
             ""});
  const std::unique_ptr<hpp::DdsBus> bus_ptr = LatencyBus(domain, partition, "bench_rt_reader");
  hpp::DdsBus& bus = *bus_ptr;
  auto r = bus.CreateReader<hpp::msg::GridFrequency>(hpp::kTopicGridFrequency, "grid->asset");
  std::vector<double> us;
  const auto deadline = Clock::now() + std::chrono::seconds(30) +
                        std::chrono::milliseconds(static_cast<std::int64_t>(1000.0 * samples / rate_hz));
  std::uint64_t seen = bus.signal().count();
  while (static_cast<int>(us.size()) < samples && Clock::now() < deadline) {
    seen = bus.signal().WaitChange(seen, Clock::now() + std::chrono::milliseconds(100));
    for (const auto& i : r->Take(hpp::kZeroTime)) {
      us.push_back(static_cast<double>(i.wall_recv_ns - i.sample.wall_send_ns()) * 1e-3);
    }
  }
  AllExitedCleanly(sup, 1, std::chrono::seconds(10));
  if (us.empty()) {
    std::printf("  real-time latency: no samples received\n");
    return;
  }
  std::sort(us.begin(), us.end());
  auto q = [&](double p) { return us[std::min(us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(us.size())))]; };
  std::printf("  real-time one-way latency over %zu samples at %.0f Hz (2 processes, shared memory): "
              "p50 %.1f us, p99 %.1f us, max %.1f us\n",
              us.size(), rate_hz, q(0.5), q(0.99), us.back());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Lockstep ticks/s (in-process vs multi-process) and real-time DDS latency"};
  double end_s = 20.0;
  int repeat = 3, samples = 2000, domain = 200;
  std::vector<std::uint32_t> plant_counts{1};
  double rate_hz = 100.0;
  bool rt_writer = false;
  std::string partition;
  app.add_option("--end-s", end_s, "sim seconds of each toy-loop run");
  app.add_option("--plants", plant_counts, "plant counts to run (processes = plants + 2), e.g. --plants 1 10 38");
  app.add_option("--repeat", repeat, "runs per configuration (best and median are printed)");
  app.add_option("--latency-samples", samples, "samples of the real-time latency test (0: skip)");
  app.add_option("--rate-hz", rate_hz, "publication rate of the latency test");
  app.add_option("--domain", domain, "DDS domain id 0..232");
  app.add_flag("--rt-writer", rt_writer, "internal: run as the writer process of the latency test");
  app.add_option("--partition", partition, "internal: DDS partition of the latency test");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  if (rt_writer) return LatencyWriterChild(domain, partition, samples, rate_hz);
  const hpp::SimTime end = hpp::SimTime::FromSeconds(end_s);
  const double base_ticks = static_cast<double>(end.DivFloor(hpp::kDefaultBaseStep));
  for (std::uint32_t plants : plant_counts) {
    std::printf("toy loop with %u plant(s) = %u processes (operator 100 ms, controller 20 ms, plants 10 ms; "
                "base step 10 ms), %.0f sim s = %.0f base ticks\n",
                plants, plants + 2, end_s, base_ticks);
    std::vector<double> in, multi;
    for (int i = 0; i < repeat; ++i) in.push_back(InProcessRun(end, plants));
    for (int i = 0; i < repeat; ++i) {
      const auto r = MultiProcessRun(end, domain, i, plants);
      if (!r.ok) std::printf("  multi-process run %d FAILED\n", i);
      std::printf("  multi-process run %d: handshake (spawn+discovery) %.3f s, run %.3f s\n", i, r.handshake_s, r.run_s);
      multi.push_back(r.run_s);
    }
    std::sort(in.begin(), in.end());
    std::sort(multi.begin(), multi.end());
    auto report = [&](const char* what, const std::vector<double>& v) {
      std::printf("  %-14s best %.4f s (%.0f base ticks/s, real-time factor %.0fx), median %.4f s (%.0f base ticks/s)\n",
                  what, v.front(), base_ticks / v.front(), end_s / v.front(), v[v.size() / 2],
                  base_ticks / v[v.size() / 2]);
    };
    report("in-process:", in);
    report("multi-process:", multi);
  }
  if (samples > 0) LatencyBench(domain + 1, samples, rate_hz);
  return 0;
}
