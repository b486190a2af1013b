facet_add_test_suite(evaluation DEPS facet::evaluation)
