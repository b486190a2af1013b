facet_add_module(field DEPS facet::sensor facet::filter facet::voxel facet::io facet::registration)
