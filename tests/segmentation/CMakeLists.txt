facet_add_test_suite(segmentation DEPS facet::segmentation facet::sensor facet::io)
