namespace facet::search {}
