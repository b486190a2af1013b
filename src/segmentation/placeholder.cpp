namespace facet::segmentation {}
