facet_add_test_suite(field DEPS facet::field facet::sensor)
