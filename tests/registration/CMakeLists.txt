facet_add_test_suite(registration DEPS facet::registration facet::sensor facet::io)
