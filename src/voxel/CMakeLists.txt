facet_add_module(voxel DEPS facet::core)
