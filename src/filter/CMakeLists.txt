facet_add_module(filter DEPS facet::core)
