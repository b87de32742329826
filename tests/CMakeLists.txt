find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per stage or module; meshes are generated in the tests.
# Each links the layer it tests: the readers' tests link sherd::io alone,
# so that io calling up into the pipeline or the report fails to link.
function(sherd_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  if(name MATCHES "^read_mesh_")
    set(library sherd::io)
  elseif(name MATCHES "^synth_")
    # Ground-truth tests (synthetic fragments, evaluation, calibration) also
    # need the generator library; the core tests do not link OpenVDB.
    set(library sherd::sherd sherd::synth)
  elseif(name MATCHES "^(eval|calibrate|quality)_")
    set(library sherd::sherd sherd::eval)
  elseif(name MATCHES "^render_")
    set(library sherd::sherd PNG::PNG)  # reads the PNG back
  else()
    set(library sherd::sherd)
  endif()
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main TBB::tbb
                        fmt::fmt nlohmann_json::nlohmann_json sherd_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    SHERD_CLI="$<TARGET_FILE:sherd_cli>"
    SHERD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SHERD_REAL_DATA="${CMAKE_SOURCE_DIR}/../shared/data/real")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB SHERD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${SHERD_TESTS})
  get_filename_component(name ${source} NAME_WE)
  sherd_test(${name})
endforeach()

# The layers include only downwards (CMakeLists.txt): io only the mesh,
# core neither io nor what sits above it, report not eval. The second test
# shows the check failing on a tree where io includes the pipeline.
add_test(NAME layers_include_only_downwards
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME layers_check_catches_io_including_the_pipeline
         COMMAND ${CMAKE_COMMAND} -DSELF_TEST=${CMAKE_CURRENT_BINARY_DIR}/layers_self_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)

# find_package(sherd) from an install: `cmake --install` into a folder of
# the build, then a consumer project of one source file (install_consumer/)
# configured, built and run against it with sherd::sherd and sherd::eval.
add_test(NAME install_and_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test
                 -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 300
  PASS_REGULAR_EXPRESSION "install_consumer: read 4 vertices, [0-9]+ faces, adjusted Rand index 1")

# The real-scan tests say why they do not run and how to point them at the
# scans: with SHERD_REAL_DATA naming a folder without them, they fail with
# that line.
add_test(NAME real_scans_say_where_to_find_the_scans COMMAND real_scans_test --gtest_filter=RealBrick.*)
set_tests_properties(real_scans_say_where_to_find_the_scans PROPERTIES
  ENVIRONMENT SHERD_REAL_DATA=${CMAKE_CURRENT_BINARY_DIR}/no-scans-here
  PASS_REGULAR_EXPRESSION "SHERD_REAL_DATA=[^ ]*/no-scans-here holds no brick_part02\\.obj: .*set SHERD_REAL_DATA to the folder that holds them")

# The page of `sherd segment --html` in headless Chromium (web/test/): it
# draws offline, is not blank, and its switches change it.
if(SHERD_HAS_VIEWER)
  find_program(SHERD_NODE node)
  find_program(SHERD_CHROMIUM NAMES chromium chromium-browser)
  if(SHERD_NODE AND SHERD_CHROMIUM)
    add_test(NAME viewer_page_in_chromium
             COMMAND ${SHERD_NODE} ${CMAKE_SOURCE_DIR}/web/test/viewer_test.mjs $<TARGET_FILE:sherd_cli>
                     ${CMAKE_CURRENT_BINARY_DIR}/viewer_test ${SHERD_CHROMIUM})
    set_tests_properties(viewer_page_in_chromium PROPERTIES TIMEOUT 180)
  elseif(SHERD_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "SHERD_VIEWER=ON needs node and chromium for its browser test (scripts/setup.sh)")
  else()
    message(WARNING "node or chromium missing: the viewer's browser test is skipped")
  endif()
endif()
