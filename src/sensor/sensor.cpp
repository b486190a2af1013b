namespace facet::sensor {}
