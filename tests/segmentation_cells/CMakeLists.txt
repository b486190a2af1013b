# The cell grower's internals, in an executable of its own: steady_state_test.cpp replaces the
# global operator new to count allocations, which must not reach the other segmentation tests.
facet_add_test_suite(segmentation_cells DEPS facet::segmentation facet::sensor)
target_sources(facet_segmentation_cells_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/segmentation/synthetic_scene.cpp)
target_include_directories(facet_segmentation_cells_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/segmentation
                                                                  ${PROJECT_SOURCE_DIR}/tests/segmentation)
# Its own translation unit in unity builds: GCC would otherwise see the replaced operator delete
# (free) inlined next to allocations in the other files and warn (-Wmismatched-new-delete).
set_source_files_properties(steady_state_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
