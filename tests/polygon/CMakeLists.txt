facet_add_test_suite(polygon DEPS facet::polygon facet::segmentation facet::sensor facet::io)
