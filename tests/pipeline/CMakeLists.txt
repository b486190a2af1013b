facet_add_test_suite(pipeline DEPS facet::pipeline facet::sensor facet::io PNG::PNG)
