# Benchmarks and peer comparisons (optional: cmake --preset bench). Peers are found when
# scripts/install-bench-deps.sh installed them; each peer comparison runs in the same process as
# Facet's measurement so that their ratio is meaningful on a shared, noisy machine.
# Debian's PCL io pulls in VTK, whose exported targets name MPI::MPI_C.
enable_language(C)
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.13 QUIET COMPONENTS common io)

add_executable(facet_bench_io io_bench.cpp bench_data.cpp)
target_link_libraries(facet_bench_io PRIVATE facet::io facet::sensor benchmark::benchmark)
target_compile_definitions(facet_bench_io PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_io)
if(PCL_FOUND)
  target_sources(facet_bench_io PRIVATE io_bench_pcl.cpp)
  target_include_directories(facet_bench_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(facet_bench_io PRIVATE ${PCL_LIBRARIES})
  target_compile_definitions(facet_bench_io PRIVATE FACET_BENCH_WITH_PCL=1)
  # PCL's headers are not warning-clean under our flags.
  target_compile_options(facet_bench_io PRIVATE -Wno-error)
endif()
