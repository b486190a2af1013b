add_subdirectory(facet)
