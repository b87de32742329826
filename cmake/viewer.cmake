# The 3D viewer of `sherd segment --html` (web/): three.js and web/src
# bundled by esbuild at build time into one script, which is embedded with
# the page template into sherd_report, so that `sherd` writes self-contained
# pages with nothing to find at run time. The npm packages come from
# web/package-lock.json (`npm ci`, run by scripts/setup.sh); no copy of
# three.js is committed.
set(SHERD_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(SHERD_ESBUILD ${SHERD_WEB_DIR}/node_modules/.bin/esbuild)
set(SHERD_VIEWER_EMBEDDED ${CMAKE_BINARY_DIR}/web/viewer_embedded.cpp)
set(SHERD_HAS_VIEWER OFF)
if(NOT SHERD_VIEWER STREQUAL "OFF")
  if(EXISTS ${SHERD_ESBUILD} AND EXISTS ${SHERD_WEB_DIR}/node_modules/three/package.json)
    set(SHERD_HAS_VIEWER ON)
  elseif(SHERD_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "SHERD_VIEWER=ON but web/node_modules is missing: run scripts/setup.sh (npm ci in web/)")
  else()
    message(WARNING "web/node_modules is missing (scripts/setup.sh installs it): sherd segment --html will not be "
                    "available in this build")
  endif()
endif()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/web)
if(SHERD_HAS_VIEWER)
  file(GLOB SHERD_WEB_SOURCES CONFIGURE_DEPENDS ${SHERD_WEB_DIR}/src/*.js)
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/web/viewer.js
    COMMAND ${SHERD_ESBUILD} src/viewer.js --bundle --minify --format=iife --target=es2020 --log-level=warning
            --outfile=${CMAKE_BINARY_DIR}/web/viewer.js
    DEPENDS ${SHERD_WEB_SOURCES} ${SHERD_WEB_DIR}/package-lock.json
    WORKING_DIRECTORY ${SHERD_WEB_DIR}
    COMMENT "Bundling the viewer (three.js and web/src) with esbuild")
  add_custom_command(
    OUTPUT ${SHERD_VIEWER_EMBEDDED}
    COMMAND ${CMAKE_COMMAND} -DSCRIPT=${CMAKE_BINARY_DIR}/web/viewer.js -DPAGE=${SHERD_WEB_DIR}/src/page.html
            -DOUT=${SHERD_VIEWER_EMBEDDED} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
    DEPENDS ${CMAKE_BINARY_DIR}/web/viewer.js ${SHERD_WEB_DIR}/src/page.html
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
    COMMENT "Embedding the viewer into sherd")
else()
  set(_stub "#include <string_view>\nnamespace sherd::viewer {\nextern const std::string_view script, page;\n"
            "const std::string_view script, page;\n}\n")
  file(CONFIGURE OUTPUT ${SHERD_VIEWER_EMBEDDED} CONTENT "${_stub}")
endif()
target_sources(sherd_report PRIVATE ${SHERD_VIEWER_EMBEDDED})
