# The cell grower's internals, in an executable of its own: counting_new.cpp replaces the
# global operator new to count allocations, which must not reach the other segmentation tests.
facet_add_test_suite(segmentation_cells DEPS facet::segmentation facet::sensor)
target_sources(facet_segmentation_cells_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/segmentation/synthetic_scene.cpp)
target_include_directories(facet_segmentation_cells_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/segmentation
                                                                  ${PROJECT_SOURCE_DIR}/tests/segmentation)
# Its own translation unit in unity builds (see the file comment).
set_source_files_properties(counting_new.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
