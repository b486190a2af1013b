facet_add_test_suite(io DEPS facet::io)
