// Reading and writing a 640×480 PCD frame, Facet against PCL's reader in the same process
// (io_bench_pcl.cpp, when PCL is installed). Run pinned to one core: taskset -c 1 facet_bench_io.
#include <benchmark/benchmark.h>

#include "bench_data.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"

namespace {

void BM_FacetParsePcdBinaryCompressed(benchmark::State& state) {
  const std::string bytes = facet::io::ReadWholeFile(facet::bench::KinectFramePcd());
  for (auto _ : state) benchmark::DoNotOptimize(facet::io::ParsePcd(bytes, "frame.pcd"));
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_FacetParsePcdBinaryCompressed)->Unit(benchmark::kMillisecond);

void BM_FacetReadPcdFile(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(facet::io::ReadPcd(facet::bench::KinectFramePcd()));
}
BENCHMARK(BM_FacetReadPcdFile)->Unit(benchmark::kMillisecond);

void BM_FacetEncodePcd(benchmark::State& state) {
  const facet::PointCloud cloud = facet::io::ReadPcd(facet::bench::KinectFramePcd());
  const auto encoding = static_cast<facet::io::PcdEncoding>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(facet::io::EncodePcd(cloud, encoding));
}
BENCHMARK(BM_FacetEncodePcd)->Arg(0)->Arg(1)->Arg(2)->ArgNames({"encoding"})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
