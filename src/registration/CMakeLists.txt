find_package(Ceres REQUIRED)
facet_add_module(registration DEPS facet::core facet::search PRIVATE_DEPS Ceres::ceres)
