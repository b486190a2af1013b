facet_add_module(io DEPS facet::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS facet_lzf PNG::PNG TIFF::TIFF ZLIB::ZLIB)
