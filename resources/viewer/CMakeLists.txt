# The 3D viewer of report.html: viewer.js and three.js bundled by esbuild into one script,
# share/protoplan/report_viewer.js, that the host embeds in every report (so the report opens
# offline). npm installs the versions pinned in package-lock.json into the build tree (from the
# registry the first time, from npm's cache after); the tests use its gltf-validator.
find_program(PROTOPLAN_NPM npm)
find_program(PROTOPLAN_NODE node)
if(NOT PROTOPLAN_NPM OR NOT PROTOPLAN_NODE)
  message(FATAL_ERROR "the report's 3D viewer is built with Node.js and npm: install the Debian packages nodejs and npm (.ci/setup does)")
endif()

set(_dir ${PROJECT_BINARY_DIR}/viewer)
set(_stamp ${_dir}/node_modules/.package-lock.json)
set(PROTOPLAN_VIEWER_MODULES ${_dir}/node_modules CACHE INTERNAL "node_modules of the viewer (gltf-validator for the tests)")
set(PROTOPLAN_VIEWER_SCRIPT ${PROJECT_BINARY_DIR}/share/protoplan/report_viewer.js CACHE INTERNAL "the bundled viewer")
file(MAKE_DIRECTORY ${_dir})
add_custom_command(OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${_dir}
  COMMAND ${PROTOPLAN_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${_dir}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: three.js, esbuild and gltf-validator (resources/viewer/package-lock.json)"
  VERBATIM)
add_custom_command(OUTPUT ${PROTOPLAN_VIEWER_SCRIPT}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${_dir}/node_modules
          ${_dir}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js --bundle --minify --format=iife
          --legal-comments=eof --log-level=warning --outfile=${PROTOPLAN_VIEWER_SCRIPT}
  WORKING_DIRECTORY ${_dir}
  DEPENDS ${_stamp} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js
  COMMENT "esbuild: the report's 3D viewer (share/protoplan/report_viewer.js)"
  VERBATIM)
add_custom_target(protoplan_viewer DEPENDS ${PROTOPLAN_VIEWER_SCRIPT})
install(FILES ${PROTOPLAN_VIEWER_SCRIPT} DESTINATION ${CMAKE_INSTALL_DATADIR}/protoplan)
