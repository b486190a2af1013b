facet_add_test_suite(classify DEPS facet::classify facet::sensor facet::io)
