// Google Benchmark of Identifier::update (not built by CMake: no benchmark
// glob yet). Build by hand after building ident_tests in build-ident:
//   g++ -O2 -std=c++20 -DNDEBUG -I include -I tests -I /usr/include/opencv4 \
//     -I /usr/include/eigen3 tests/ident/bench/identifier_bench.cpp \
//     build-ident/libtwinsight_ident.a build-ident/libtwinsight_track.a \
//     build-ident/libtwinsight_config.a build-ident/libtwinsight_core.a \
//     -lbenchmark -lopencv_core -lyaml-cpp -lpthread -o /tmp/identifier_bench
// Args: robots r, tracklets n; 30-slot tracklet history, default config (10 used).
#include <benchmark/benchmark.h>

#include "ident/scenario.hpp"
using namespace twinsight;
using namespace twinsight::ident;
static void BM_Update(benchmark::State& st) {
  const int r = static_cast<int>(st.range(0));
  const int n = static_cast<int>(st.range(1));
  testing::ScriptedLookup lookup;
  for (int j = 0; j < r; ++j) {
    lookup.listed.push_back(j);
    lookup.streams[j] = [j](int f) { return j * 1.1 + 0.01 * f; };
  }
  testing::ScriptedTracks tracks(3, 30);
  for (int f = 0; f < 30; ++f)
    for (int i = 0; i < n; ++i)
      tracks.see(i, f, {3.0 + 0.01 * f, -2.0 + i * 0.8}, (i % r) * 1.1 + 0.01 * f);
  const auto list = tracks.list();
  Identifier ident;
  int f = 30;
  for (auto _ : st) {
    benchmark::DoNotOptimize(ident.update(list, lookup, testing::stamp_of(f)));
  }
}
BENCHMARK(BM_Update)
    ->Args({2, 2})
    ->Args({5, 6})
    ->Args({10, 12})
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_MAIN();
