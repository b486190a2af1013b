facet_add_test_suite(core DEPS facet::core)
