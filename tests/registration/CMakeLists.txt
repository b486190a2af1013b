facet_add_test_suite(registration DEPS facet::registration facet::sensor facet::io)
# voxel_planes_test.cpp checks the module's private hash grid (src/registration/voxel_planes.hpp).
target_include_directories(facet_registration_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/registration)
