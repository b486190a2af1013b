facet_add_test_suite(cli DEPS facet::io facet::sensor facet::segmentation)
