facet_add_module(evaluation DEPS facet::core facet::io)
