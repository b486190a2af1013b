facet_add_module(segmentation DEPS facet::core facet::search)
# Step 6 of the cell grower in a translation unit of its own: as a unity member it shifts the
# unity batches, and GCC then inlines differently in the label stage (+1.6 % instructions measured).
set_source_files_properties(cell_leftovers.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The cell side's box counts (cell_size.cpp) likewise: kept out of the batches measured above.
set_source_files_properties(cell_size.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
