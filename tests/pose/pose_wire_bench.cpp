// Google Benchmark of the pose wire codec (not built by CMake yet; see the build line below).
//   g++ -std=c++20 -O2 -DNDEBUG -Iinclude tests/pose/pose_wire_bench.cpp
//       -lbenchmark -lpthread -lcrypto -o /tmp/pose_wire_bench
//   /tmp/pose_wire_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "twinsight/pose/pose_wire.hpp"

namespace {

using namespace twinsight::pose;

std::vector<std::uint8_t> key() {
  std::vector<std::uint8_t> k(32);
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i);
  return k;
}

PosePacket packet(std::size_t robots) {
  PosePacket p;
  p.team_id = 1;
  p.observer_id = 2;
  p.seq = 1;
  for (std::size_t i = 0; i < robots; ++i) {
    RobotPose r;
    r.robot_id = static_cast<std::uint8_t>(i);
    r.x_m = 0.5F * static_cast<float>(i);
    p.robots.push_back(r);
  }
  return p;
}

void BM_Encode(benchmark::State& state) {
  const auto k = key();
  const PosePacket p = packet(static_cast<std::size_t>(state.range(0)));
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode(p, k, out));
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Encode)->Arg(0)->Arg(4)->Arg(16);

void BM_Decode(benchmark::State& state) {  // framing + MAC + parse
  const auto k = key();
  const PosePacket p = packet(static_cast<std::size_t>(state.range(0)));
  std::vector<std::uint8_t> bytes;
  encode(p, k, bytes);
  PosePacket out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode(bytes.data(), bytes.size(), k, out));
  }
}
BENCHMARK(BM_Decode)->Arg(0)->Arg(4)->Arg(16);

void BM_ReplayWindow(benchmark::State& state) {
  ReplayWindow w;
  std::uint64_t seq = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.check_and_update(seq));
    seq += (seq % 3 == 0) ? 2 : 1;
  }
}
BENCHMARK(BM_ReplayWindow);

void BM_RejectJunk(benchmark::State& state) {
  const auto k = key();
  const std::vector<std::uint8_t> junk(200, 0x42);
  PosePacket out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode(junk.data(), junk.size(), k, out));
  }
}
BENCHMARK(BM_RejectJunk);

}  // namespace

BENCHMARK_MAIN();
