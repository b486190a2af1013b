facet_add_module(segmentation DEPS facet::core facet::search)
