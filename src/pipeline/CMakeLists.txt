include(FacetViewer)
facet_add_module(pipeline DEPS facet::core facet::io facet::segmentation facet::evaluation facet::polygon
                 facet::registration facet::semantic facet::classify facet::field facet::filter nlohmann_json::nlohmann_json PRIVATE_DEPS facet_viewer_bundle)
