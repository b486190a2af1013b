facet_add_module(scanmatch DEPS facet::core facet::io PRIVATE_DEPS PNG::PNG facet::registration facet::polygon)
