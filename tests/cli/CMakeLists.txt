facet_add_test_suite(cli DEPS facet::io facet::sensor facet::segmentation)
add_dependencies(facet_cli_tests facet)
target_compile_definitions(facet_cli_tests PRIVATE FACET_CLI_PATH="$<TARGET_FILE:facet>")
target_compile_definitions(facet_cli_tests PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
