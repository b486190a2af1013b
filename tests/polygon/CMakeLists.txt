facet_add_test_suite(polygon DEPS facet::polygon facet::segmentation facet::sensor facet::io)
# The comparison with quadric mesh simplification (seed 001 §4, QSlim) uses meshoptimizer when
# installed (Debian: libmeshoptimizer-dev); the test is skipped without it.
find_package(meshoptimizer QUIET)
if(meshoptimizer_FOUND)
  target_link_libraries(facet_polygon_tests PRIVATE meshoptimizer::meshoptimizer)
  target_compile_definitions(facet_polygon_tests PRIVATE FACET_HAVE_MESHOPTIMIZER=1)
endif()
# The parallel outlines' tests run inside their own task arenas and loops.
target_link_libraries(facet_polygon_tests PRIVATE TBB::tbb)
