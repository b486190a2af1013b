// The peer: PCL 1.13's PCDReader on the same file, into the point type that holds its fields.
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "bench_data.hpp"

namespace {

void BM_PclReadPcdFile(benchmark::State& state) {
  pcl::PCDReader reader;
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    if (reader.read(facet::bench::KinectFramePcd(), cloud) != 0) state.SkipWithError("PCL could not read the file");
    benchmark::DoNotOptimize(cloud);
  }
}
BENCHMARK(BM_PclReadPcdFile)->Unit(benchmark::kMillisecond);

void BM_PclReadPcdBlob(benchmark::State& state) {
  pcl::PCDReader reader;
  for (auto _ : state) {
    pcl::PCLPointCloud2 blob;
    if (reader.read(facet::bench::KinectFramePcd(), blob) != 0) state.SkipWithError("PCL could not read the file");
    benchmark::DoNotOptimize(blob);
  }
}
BENCHMARK(BM_PclReadPcdBlob)->Unit(benchmark::kMillisecond);

}  // namespace
