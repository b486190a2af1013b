facet_add_test_suite(scanmatch DEPS facet::scanmatch facet::sensor facet::io facet::evaluation)
