# Benchmarks and peer comparisons (optional: cmake --preset bench). Peers are found when
# scripts/install-bench-deps.sh installed them; each peer comparison runs in the same process as
# Facet's measurement so that their ratio is meaningful on a shared, noisy machine.
# Debian's PCL io pulls in VTK, whose exported targets name MPI::MPI_C.
enable_language(C)
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.13 QUIET COMPONENTS common io features filters search segmentation sample_consensus surface registration)
find_package(Open3D QUIET)
find_package(OpenCV QUIET COMPONENTS core rgbd)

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

# What the table-writing benchmarks share: their options and writing their tables (report.hpp).
add_library(facet_bench_report STATIC report.cpp)
target_link_libraries(facet_bench_report PUBLIC facet::io CLI11::CLI11 nlohmann_json::nlohmann_json)
facet_warnings(facet_bench_report)

# facet_bench_with_peers(TARGET [PCL] [OPEN3D] [OPENCV] SOURCES f...): links the named peers that
# were found, defines FACET_BENCH_WITH_<PEER>=1, and lets SOURCES (the files that include the
# peers' headers, which are not warning-clean under our flags) warn without failing.
function(facet_bench_with_peers target)
  cmake_parse_arguments(ARG "PCL;OPEN3D;OPENCV" "" "SOURCES" ${ARGN})
  set(any OFF)
  if(ARG_PCL AND PCL_FOUND)
    target_include_directories(${target} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${PCL_LIBRARIES})
    target_compile_definitions(${target} PRIVATE FACET_BENCH_WITH_PCL=1)
    set(any ON)
  endif()
  if(ARG_OPEN3D AND Open3D_FOUND)
    target_link_libraries(${target} PRIVATE Open3D::Open3D)
    target_compile_definitions(${target} PRIVATE FACET_BENCH_WITH_OPEN3D=1)
    set(any ON)
  endif()
  if(ARG_OPENCV AND OpenCV_FOUND)
    target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE ${OpenCV_LIBS})
    target_compile_definitions(${target} PRIVATE FACET_BENCH_WITH_OPENCV=1)
    set(any ON)
  endif()
  if(any AND ARG_SOURCES)
    set_source_files_properties(${ARG_SOURCES} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS "-Wno-error")
  endif()
endfunction()

# Plane extraction: Facet against PCL, Open3D and OpenCV-contrib on the same frames (planes/).
add_executable(facet_bench_planes planes/planes_bench.cpp planes/frames.cpp planes/facet_methods.cpp
                                  planes/peers_absent.cpp)
target_link_libraries(facet_bench_planes PRIVATE facet::segmentation facet::evaluation facet::io facet::sensor
                                                 facet_bench_report)
target_compile_definitions(facet_bench_planes PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_planes)
if(PCL_FOUND)
  target_sources(facet_bench_planes PRIVATE planes/pcl_methods.cpp)
endif()
if(Open3D_FOUND)
  target_sources(facet_bench_planes PRIVATE planes/open3d_methods.cpp)
endif()
if(OpenCV_FOUND)
  target_sources(facet_bench_planes PRIVATE planes/opencv_methods.cpp)
endif()
facet_bench_with_peers(facet_bench_planes PCL OPEN3D OPENCV
                       SOURCES planes/pcl_methods.cpp planes/open3d_methods.cpp planes/opencv_methods.cpp)

# Seed 000 table II / fig. 4: segmentation time against cloud size (planes/scaling_bench.cpp).
add_executable(facet_bench_planes_scaling planes/scaling_bench.cpp)
target_link_libraries(facet_bench_planes_scaling PRIVATE facet::segmentation facet::io facet::sensor
                                                         facet_bench_report)
facet_warnings(facet_bench_planes_scaling)

# The cell grower alone, warm workspace: medians, result hashes, per-plane overlaps (planes/cells_bench.cpp).
add_executable(facet_bench_cells planes/cells_bench.cpp planes/frames.cpp)
target_link_libraries(facet_bench_cells PRIVATE facet::segmentation facet::io facet::sensor)
target_compile_definitions(facet_bench_cells PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_cells)

# Polygons: Facet's outlines + triangulation against PCL's ConcaveHull on the same regions.
add_executable(facet_bench_polygons polygons/polygons_bench.cpp planes/frames.cpp)
target_link_libraries(facet_bench_polygons PRIVATE facet::polygon facet::segmentation facet::io facet::sensor
                                                   facet_bench_report)
target_compile_definitions(facet_bench_polygons PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_polygons)
facet_bench_with_peers(facet_bench_polygons PCL SOURCES polygons/polygons_bench.cpp)

# Registration: Facet's ICP against PCL ICP/GICP and Open3D ICP/GICP on the same pairs.
add_executable(facet_bench_registration registration/registration_bench.cpp)
target_link_libraries(facet_bench_registration PRIVATE facet::registration facet::io facet::sensor
                                                       facet_bench_report)
target_compile_definitions(facet_bench_registration PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_registration)
facet_bench_with_peers(facet_bench_registration PCL OPEN3D SOURCES registration/registration_bench.cpp)

# Semantic labels (seed 003 §3) against SWI-Prolog on the exported program, and the refinement (§4).
add_executable(facet_bench_semantic semantic/semantic_bench.cpp)
target_include_directories(facet_bench_semantic PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(facet_bench_semantic PRIVATE facet::semantic facet::segmentation facet::sensor facet::io
                                                   facet_bench_report)
target_compile_definitions(facet_bench_semantic PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_semantic)


# Scale selection + features (seed 002) against PCL's NormalEstimation at a fixed k (classify/).
add_executable(facet_bench_classify classify/classify_bench.cpp)
target_link_libraries(facet_bench_classify PRIVATE facet::classify facet::io facet_bench_report)
target_compile_definitions(facet_bench_classify PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_classify)
facet_bench_with_peers(facet_bench_classify PCL SOURCES classify/classify_bench.cpp)
# Field robot (seed 004): per-frame pipeline, 3D morphology, voxel insertion against OctoMap.
find_package(octomap QUIET)
add_executable(facet_bench_field field/field_bench.cpp)
target_link_libraries(facet_bench_field PRIVATE facet::field facet::sensor facet_bench_report)
facet_warnings(facet_bench_field)
if(octomap_FOUND)
  target_include_directories(facet_bench_field SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(facet_bench_field PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(facet_bench_field PRIVATE FACET_BENCH_WITH_OCTOMAP=1)
endif()

# 2D scan matching (issue 4): likelihood-field matching against plain point-to-point ICP, and the Intel log.
add_executable(facet_bench_scanmatch scanmatch/scanmatch_bench.cpp)
target_link_libraries(facet_bench_scanmatch PRIVATE facet::scanmatch facet::registration facet::sensor facet::io
                                                    facet_bench_report)
target_compile_definitions(facet_bench_scanmatch PRIVATE FACET_SHARED_DATA_DIR="${FACET_SHARED_DATA_DIR}")
facet_warnings(facet_bench_scanmatch)
