namespace facet::polygon {}
