facet_add_test_suite(search DEPS facet::search)
