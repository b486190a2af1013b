# The report's 3D viewer: web/src/*.js and three.js (from npm, versions pinned by
# web/package-lock.json) bundled by esbuild into one script at build time, then embedded in the
# facet_viewer_bundle library as a byte array, so report.html is self-contained (no CDN).
#
# FACET_BUILD_VIEWER=OFF (or no node/npm) builds the library with an empty script: reports then
# say that the 3D viewer was not built, and everything else works.
set(viewer_default ON)
if(FACET_BUILD_FUZZERS)
  set(viewer_default OFF)  # the fuzzers never write a report
endif()
option(FACET_BUILD_VIEWER "Bundle the three.js report viewer (needs node and npm)" ${viewer_default})

set(viewer_out "${CMAKE_BINARY_DIR}/web")
set(viewer_cpp "${viewer_out}/viewer_bundle.cpp")
file(GLOB viewer_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/web/src/*.js")

find_program(FACET_NPM npm)
find_program(FACET_NODE node)
if(FACET_BUILD_VIEWER AND (NOT FACET_NPM OR NOT FACET_NODE))
  message(FATAL_ERROR "the report viewer needs node and npm: run scripts/install-deps.sh, or configure with -DFACET_BUILD_VIEWER=OFF")
endif()

if(FACET_BUILD_VIEWER)
  add_custom_command(
    OUTPUT "${viewer_out}/node_modules/.package-lock.json"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${viewer_out}"
    COMMAND ${CMAKE_COMMAND} -E copy "${PROJECT_SOURCE_DIR}/web/package.json" "${PROJECT_SOURCE_DIR}/web/package-lock.json" "${viewer_out}/"
    COMMAND ${FACET_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY "${viewer_out}"
    DEPENDS "${PROJECT_SOURCE_DIR}/web/package.json" "${PROJECT_SOURCE_DIR}/web/package-lock.json"
    COMMENT "npm ci: three.js and esbuild for the report viewer"
    VERBATIM)
  add_custom_command(
    OUTPUT "${viewer_out}/viewer.bundle.js"
    COMMAND ${CMAKE_COMMAND} -E copy_directory "${PROJECT_SOURCE_DIR}/web/src" "${viewer_out}/src"
    COMMAND ${FACET_NODE} node_modules/esbuild/bin/esbuild src/viewer.js --bundle --minify
            --format=iife --target=es2020 --legal-comments=eof --log-level=warning
            --outfile=viewer.bundle.js
    WORKING_DIRECTORY "${viewer_out}"
    DEPENDS ${viewer_sources} "${viewer_out}/node_modules/.package-lock.json"
    COMMENT "esbuild: bundling the report viewer"
    VERBATIM)
  set(viewer_js "${viewer_out}/viewer.bundle.js")
else()
  set(viewer_js "${viewer_out}/viewer.empty.js")
  file(WRITE "${viewer_js}" "")
endif()

add_custom_command(
  OUTPUT "${viewer_cpp}"
  COMMAND ${CMAKE_COMMAND} -DIN=${viewer_js} -DOUT=${viewer_cpp} -DSYMBOL=kViewerScript
          -DNAMESPACE=facet::pipeline::detail -P "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
  DEPENDS "${viewer_js}" "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
  COMMENT "embedding the report viewer"
  VERBATIM)
add_library(facet_viewer_bundle STATIC "${viewer_cpp}")
target_compile_features(facet_viewer_bundle PUBLIC cxx_std_20)
set_target_properties(facet_viewer_bundle PROPERTIES POSITION_INDEPENDENT_CODE ON)
