# libFuzzer targets, one per reader: fuzz/<name>_fuzz.cpp -> facet_fuzz_<name>; their seed corpus
# is written by facet_make_seeds (fuzz/make_seeds.cpp). Configure with clang: scripts/fuzz.sh
# builds them, writes the seeds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FACET_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp")
foreach(src ${fuzz_sources})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  add_executable(facet_fuzz_${name} ${src})
  target_link_libraries(facet_fuzz_${name} PRIVATE facet::io facet::sensor)
  target_compile_options(facet_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(facet_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

add_executable(facet_make_seeds make_seeds.cpp)
target_link_libraries(facet_make_seeds PRIVATE facet::io ZLIB::ZLIB)
# The libraries of this build carry the sanitizers' instrumentation: link their runtimes.
target_compile_options(facet_make_seeds PRIVATE -fsanitize=address,undefined)
target_link_options(facet_make_seeds PRIVATE -fsanitize=address,undefined)
