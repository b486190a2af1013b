facet_add_module(scanmatch DEPS facet::core facet::io facet::sensor PRIVATE_DEPS PNG::PNG facet::registration facet::polygon)
