facet_add_test_suite(voxel DEPS facet::voxel)
