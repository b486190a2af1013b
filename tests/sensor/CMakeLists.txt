facet_add_test_suite(sensor DEPS facet::sensor)
