facet_add_module(search DEPS facet::core PRIVATE_DEPS nanoflann::nanoflann)
