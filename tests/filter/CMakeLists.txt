facet_add_test_suite(filter DEPS facet::filter facet::field facet::io)
