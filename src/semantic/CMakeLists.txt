# Semantic labels and model refinement (seed 003 §3–4). NLopt (Powell/PRAXIS, Nelder–Mead) and
# Ceres (Levenberg–Marquardt) come from Debian: libnlopt-cxx-dev, libceres-dev.
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)

# The default knowledge file is compiled in from config/knowledge/indoor.pl (one source of truth).
set(facet_knowledge_file "${PROJECT_SOURCE_DIR}/config/knowledge/indoor.pl")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${facet_knowledge_file}")
file(READ "${facet_knowledge_file}" FACET_DEFAULT_KNOWLEDGE)
configure_file(default_knowledge.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/default_knowledge.cpp" @ONLY)

facet_add_module(semantic DEPS facet::core facet::segmentation facet::polygon
                 PRIVATE_DEPS NLopt::nlopt Ceres::ceres)
target_sources(facet_semantic PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/default_knowledge.cpp")
target_include_directories(facet_semantic PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
