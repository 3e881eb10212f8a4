# The web dashboard (TypeScript, Vite, three.js; docs/dashboard.md). Node
# and npm build it outside the source tree (scripts/build-in.sh: npm ci once
# per package-lock.json into this build folder, the gRPC-web client
# generated from proto/, Vite into dist/); asbuiltd serves dist/ with
# --static-dir. Tests (label "web"): the build itself (a fixture), the
# Vitest component tests, and the end-to-end test in headless Chromium
# against the real asbuiltd. Without node the folder is skipped.
find_program(ASBUILT_NODE node)
find_program(ASBUILT_NPM npm)
if(NOT ASBUILT_NODE OR NOT ASBUILT_NPM)
  message(STATUS "clients/web: node/npm not found: the dashboard and its tests are left out")
  return()
endif()

set(web_build "${CMAKE_CURRENT_BINARY_DIR}")
set(web_app "${web_build}/app")
set(build_script "${CMAKE_CURRENT_SOURCE_DIR}/scripts/build-in.sh")

# `cmake --build <dir> --target asbuilt-web`: the dashboard into <dir>/clients/web/dist.
add_custom_target(asbuilt-web
  COMMAND bash "${build_script}" "${CMAKE_CURRENT_SOURCE_DIR}" "${web_build}" "${PROJECT_SOURCE_DIR}/proto"
  USES_TERMINAL
  COMMENT "web dashboard (npm ci once, protoc, vite)")

if(NOT ASBUILT_BUILD_TESTS)
  return()
endif()

add_test(NAME web.build
         COMMAND bash "${build_script}" "${CMAKE_CURRENT_SOURCE_DIR}" "${web_build}" "${PROJECT_SOURCE_DIR}/proto")
set_tests_properties(web.build PROPERTIES LABELS web FIXTURES_SETUP web_dist SKIP_RETURN_CODE 77 TIMEOUT 900)

add_test(NAME web.vitest COMMAND npx vitest run --reporter=verbose WORKING_DIRECTORY "${web_app}")
set_tests_properties(web.vitest PROPERTIES LABELS web FIXTURES_REQUIRED web_dist TIMEOUT 300)

# tools/ (asbuilt-synth) is configured after clients/: its target is named, not tested for.
if(TARGET asbuiltd AND EXISTS "${PROJECT_SOURCE_DIR}/tools/asbuilt_synth/CMakeLists.txt")
  add_test(NAME web.e2e_dashboard
           COMMAND bash -c "if [ ! -x \"\${ASBUILT_CHROMIUM:-/usr/bin/chromium}\" ]; then echo 'chromium not installed (apt-get install chromium): skipped'; exit 77; fi; exec node e2e/dashboard_e2e.mjs \"$@\""
                   e2e --asbuiltd $<TARGET_FILE:asbuiltd> --synth $<TARGET_FILE:asbuilt-synth>
                   --static "${web_build}/dist" --work "${web_build}/e2e-work" --artifacts "${web_build}/e2e-artifacts"
           WORKING_DIRECTORY "${web_app}")
  set_tests_properties(web.e2e_dashboard PROPERTIES LABELS web FIXTURES_REQUIRED web_dist SKIP_RETURN_CODE 77
                       TIMEOUT 1200 RUN_SERIAL TRUE)
  # A BIM update from the page: a generated MEP floor (scan + IFC) uploaded,
  # bim_update submitted, its components drawn over the scan (~1 min).
  add_test(NAME web.e2e_bim_update
           COMMAND bash -c "if [ ! -x \"\${ASBUILT_CHROMIUM:-/usr/bin/chromium}\" ]; then echo 'chromium not installed (apt-get install chromium): skipped'; exit 77; fi; exec node e2e/bim_update_e2e.mjs \"$@\""
                   e2e --asbuiltd $<TARGET_FILE:asbuiltd> --synth $<TARGET_FILE:asbuilt-synth>
                   --static "${web_build}/dist" --work "${web_build}/e2e-work-bim" --artifacts "${web_build}/e2e-artifacts"
           WORKING_DIRECTORY "${web_app}")
  set_tests_properties(web.e2e_bim_update PROPERTIES LABELS web FIXTURES_REQUIRED web_dist SKIP_RETURN_CODE 77
                       TIMEOUT 900 RUN_SERIAL TRUE)
endif()
