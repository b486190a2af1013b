# Warnings are errors on our own targets only.
function(facet_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Werror)
endfunction()

# Unity builds: each target compiles its sources in batches of FACET_UNITY_BATCH files, so the
# heavy headers (Eigen, CLI11, nlohmann-json, GoogleTest) are parsed and instantiated once per batch
# instead of once per file (about 3x less compile time for the two CI builds). Names in anonymous
# namespaces must therefore be unique within a target. -DFACET_UNITY_BUILD=OFF compiles file by file.
option(FACET_UNITY_BUILD "Compile each target's sources in unity batches" ON)
set(FACET_UNITY_BATCH 8 CACHE STRING "Source files per unity batch")
function(facet_unity target)
  if(FACET_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${FACET_UNITY_BATCH})
  endif()
endfunction()

# The sanitizer build: AddressSanitizer and UndefinedBehaviorSanitizer, plus float-cast-overflow
# (a NaN or out-of-range float converted to an integer: pixel and cell indices from coordinates),
# which -fsanitize=undefined leaves out. UBSan's null, alignment and vptr checks are left out:
# together they instrument nearly every load, store and member call, doubling the compiled code of
# Eigen-heavy sources (the polygon library's first unity batch: 0.60 MB of text with ASan alone,
# 1.14 MB with every UBSan check, 0.76 MB without these three) and with it the compile time, while
# a null dereference still stops the run under ASan (its SEGV report), and misaligned scalar
# access, undefined in C++, is handled by the x86-64 and ARM64 hardware we build for (a misaligned
# aligned-SIMD access faults and is reported the same way).
set(FACET_SANITIZE_FLAGS -fsanitize=address,undefined,float-cast-overflow
  -fno-sanitize=null,alignment,vptr)
function(facet_sanitize target)
  if(FACET_SANITIZE)
    target_compile_options(${target} PRIVATE ${FACET_SANITIZE_FLAGS} -fno-omit-frame-pointer
      -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE ${FACET_SANITIZE_FLAGS})
  endif()
endfunction()

# facet_add_module(NAME DEPS a b c): one static library per folder src/NAME, named facet_NAME,
# alias facet::NAME. Sources are every .cpp of the folder.
function(facet_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  add_library(facet_${name} STATIC ${sources})
  add_library(facet::${name} ALIAS facet_${name})
  target_include_directories(facet_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(facet_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_features(facet_${name} PUBLIC cxx_std_20)
  set_target_properties(facet_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  facet_warnings(facet_${name})
  facet_sanitize(facet_${name})
  facet_unity(facet_${name})
  if(FACET_BUILD_FUZZERS)
    target_compile_options(facet_${name} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endfunction()

# facet_add_test_suite(MODULE DEPS ...): tests/MODULE/*.cpp -> facet_MODULE_tests, discovered by ctest.
function(facet_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  add_executable(facet_${name}_tests ${sources})
  target_link_libraries(facet_${name}_tests PRIVATE ${ARG_DEPS} facet_test_support GTest::gtest_main GTest::gmock)
  facet_warnings(facet_${name}_tests)
  facet_sanitize(facet_${name}_tests)
  facet_unity(facet_${name}_tests)
  gtest_discover_tests(facet_${name}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "FACET_SHARED_DATA_DIR=${FACET_SHARED_DATA_DIR}")
endfunction()
