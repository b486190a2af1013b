facet_add_module(sensor DEPS facet::core)
