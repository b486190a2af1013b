facet_add_module(registration DEPS facet::core facet::search)
