facet_add_module(polygon DEPS facet::core facet::io facet::segmentation PRIVATE_DEPS TBB::tbb)
