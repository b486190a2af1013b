facet_add_test_suite(semantic DEPS facet::semantic facet::segmentation facet::sensor facet::io)
# The SWI-Prolog cross-check runs `swipl` (Debian swi-prolog-nox) when it is on PATH.
find_program(FACET_SWIPL swipl)
if(FACET_SWIPL)
  target_compile_definitions(facet_semantic_tests PRIVATE FACET_SWIPL="${FACET_SWIPL}")
endif()
target_compile_definitions(facet_semantic_tests PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The Jacobian test reaches the refinement's internal least-squares form (src/semantic/refine_energy.hpp).
target_include_directories(facet_semantic_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/semantic)
