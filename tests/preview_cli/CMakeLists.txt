# `reachdb preview` and `reachdb view` end to end: the real binary on a real
# library of generated reaches, the PNGs read back by cairo, the viewer page
# opened from a file:// URL in headless Chromium with the network refused
# (docs/export.md, "Seeing motions").
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO_READER REQUIRED IMPORTED_TARGET cairo)
add_executable(png_colour_count png_colour_count.cpp)
target_link_libraries(png_colour_count PRIVATE PkgConfig::CAIRO_READER)

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/preview_cases.py)
set(common $<TARGET_FILE:reachdb> $<TARGET_FILE:png_colour_count> ${work}
           ${PROJECT_SOURCE_DIR}/tests/db_cli/fixtures/mocap_arm.bvh)

add_test(NAME preview_cli:setup COMMAND /usr/bin/python3 ${driver} setup ${common})
set_tests_properties(preview_cli:setup PROPERTIES FIXTURES_SETUP preview_cli_library)
foreach(case strip plot sheet sheet-cap bad-arguments view-page)
  add_test(NAME preview_cli:${case} COMMAND /usr/bin/python3 ${driver} ${case} ${common})
  set_tests_properties(preview_cli:${case} PROPERTIES FIXTURES_REQUIRED preview_cli_library
                       PASS_REGULAR_EXPRESSION "OK: " TIMEOUT 300)
endforeach()

# The viewer in a real browser: Debian's chromium (scripts/bootstrap), over
# the DevTools protocol from Node.
find_program(NODE node REQUIRED)
find_program(CHROMIUM chromium REQUIRED)
add_test(NAME preview_cli:viewer-chromium COMMAND /usr/bin/python3 ${driver} chromium ${common} ${NODE} ${CHROMIUM})
set_tests_properties(preview_cli:viewer-chromium PROPERTIES FIXTURES_REQUIRED preview_cli_library
                     PASS_REGULAR_EXPRESSION "OK: chromium" TIMEOUT 300)
