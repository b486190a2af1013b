facet_add_test_suite(classify DEPS facet::classify facet::sensor facet::io)
target_compile_definitions(facet_classify_tests PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
