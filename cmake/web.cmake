# The playground page (web/), bundled with esbuild and embedded in the binary, so that
# `cbtreq serve` serves it with no Node.js at run time. CBTREQ_WEB=AUTO builds it when node and
# npm are found (tools/deps installs them), ON requires them, OFF embeds web/fallback.html, a
# page that says how to build the playground. npm ci installs the locked dependencies into the
# build tree (web/package-lock.json), never into the sources.
set(CBTREQ_WEB AUTO CACHE STRING "Build the playground page: AUTO (when node and npm are found), ON or OFF")
set_property(CACHE CBTREQ_WEB PROPERTY STRINGS AUTO ON OFF)
find_program(CBTREQ_NODE node)
find_program(CBTREQ_NPM npm)
find_program(CBTREQ_GZIP gzip REQUIRED)

set(web_src ${CMAKE_SOURCE_DIR}/web)
set(web_bin ${CMAKE_BINARY_DIR}/web)
if(CBTREQ_WEB STREQUAL "OFF" OR (CBTREQ_WEB STREQUAL "AUTO" AND (NOT CBTREQ_NODE OR NOT CBTREQ_NPM)))
  set(CBTREQ_PLAYGROUND OFF)
  message(STATUS "cbtreq: the playground is not built (CBTREQ_WEB=${CBTREQ_WEB}; node: ${CBTREQ_NODE}, npm: ${CBTREQ_NPM}); GET / serves web/fallback.html")
elseif(NOT CBTREQ_NODE OR NOT CBTREQ_NPM)
  message(FATAL_ERROR "CBTREQ_WEB=ON needs node and npm (tools/deps installs them)")
else()
  set(CBTREQ_PLAYGROUND ON)
endif()

if(CBTREQ_PLAYGROUND)
  set(web_stamp ${web_bin}/node_modules/.package-lock.json)
  add_custom_command(OUTPUT ${web_stamp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web_bin}
    COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/package.json ${web_src}/package-lock.json ${web_bin}
    COMMAND ${CBTREQ_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${web_bin}
    DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
    COMMENT "playground: npm ci (web/package-lock.json)")
  file(GLOB web_sources CONFIGURE_DEPENDS ${web_src}/src/*.js ${web_src}/src/*.css)
  file(GLOB web_examples CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/*.json ${CMAKE_SOURCE_DIR}/examples/*.xml)
  # esbuild finds the packages through NODE_PATH, as the sources are outside the build tree.
  add_custom_command(OUTPUT ${web_bin}/dist/app.js ${web_bin}/dist/app.css
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web_bin}/node_modules
            ${web_bin}/node_modules/.bin/esbuild ${web_src}/src/main.js
            --bundle --minify --format=iife --target=es2020 --charset=utf8 --loader:.json=text
            --loader:.xml=text --log-level=warning --outfile=${web_bin}/dist/app.js
    DEPENDS ${web_stamp} ${web_sources} ${web_examples}
    COMMENT "playground: esbuild web/src/main.js")
  set(web_assets "/|text/html|${web_src}/index.html"
                 "/app.js|text/javascript|${web_bin}/dist/app.js"
                 "/app.css|text/css|${web_bin}/dist/app.css")
else()
  set(web_assets "/|text/html|${web_src}/fallback.html")
endif()

# Each asset is embedded as it is and gzip-compressed (served when the client accepts gzip).
set(web_inputs)
set(web_table)
set(web_incbin)
set(index 0)
foreach(asset IN LISTS web_assets)
  string(REPLACE "|" ";" fields "${asset}")
  list(GET fields 0 route)
  list(GET fields 1 type)
  list(GET fields 2 file)
  set(gz ${web_bin}/embed/${index}.gz)
  add_custom_command(OUTPUT ${gz}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web_bin}/embed
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${web_bin}/embed/${index}
    COMMAND ${CBTREQ_GZIP} -9 -n -f ${web_bin}/embed/${index}
    DEPENDS ${file}
    COMMENT "playground: gzip ${route}")
  list(APPEND web_inputs ${file} ${gz})
  set(sym cbtreq_asset_${index})
  string(APPEND web_incbin
    "asm(\".section .rodata\\n.balign 16\\n${sym}:\\n.incbin \\\"${file}\\\"\\n${sym}_end:\\n\"\n"
    "    \".balign 16\\n${sym}_gz:\\n.incbin \\\"${gz}\\\"\\n${sym}_gz_end:\\n.previous\\n\");\n"
    "extern \"C\" const char ${sym}[], ${sym}_end[], ${sym}_gz[], ${sym}_gz_end[];\n")
  string(APPEND web_table "      {\"${route}\", \"${type}\", view(${sym}, ${sym}_end), view(${sym}_gz, ${sym}_gz_end)},\n")
  math(EXPR index "${index} + 1")
endforeach()
if(CBTREQ_PLAYGROUND)
  set(CBTREQ_PLAYGROUND_BUILT true)
else()
  set(CBTREQ_PLAYGROUND_BUILT false)
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/web_assets.cpp.in ${CBTREQ_GENERATED}/web_assets.cpp @ONLY)
add_custom_target(cbtreq_web_assets DEPENDS ${web_inputs})
set_source_files_properties(${CBTREQ_GENERATED}/web_assets.cpp PROPERTIES OBJECT_DEPENDS "${web_inputs}")
