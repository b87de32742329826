cmake_minimum_required(VERSION 3.22)
project(sherd VERSION 0.1.0 DESCRIPTION "Segmentation of scanned relic fragments" LANGUAGES CXX)

option(SHERD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHERD_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(SHERD_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SHERD_WERROR "Treat warnings as errors" OFF)
option(SHERD_BUILD_PYTHON "Build the Python module sherd into build/python (needs pybind11 and numpy)" OFF)
set(SHERD_VIEWER AUTO CACHE STRING
    "Bundle the 3D viewer of `sherd segment --html` (needs web/node_modules, from scripts/setup.sh): AUTO, ON or OFF")
set_property(CACHE SHERD_VIEWER PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# The pictures (render_png.h): PNG via libpng, text via FreeType with the
# DejaVu fonts of fonts-dejavu-core.
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Freetype REQUIRED)
find_path(SHERD_FONT_DIR DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu REQUIRED
          DOC "folder of DejaVuSans.ttf and DejaVuSans-Bold.ttf, the pictures' fonts")
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

add_library(sherd_warnings INTERFACE)
target_compile_options(sherd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${SHERD_WERROR}>:-Werror>)

include(GNUInstallDirs)

# The library, in layers that link only downwards, so that the linker keeps
# the direction (a test program that links a lower layer alone does not
# link when that layer calls up):
#   sherd::io      mesh readers and writers (sherd/io/, src/io/), needing only
#                  the mesh (mesh.h, errors.h): a leaf under everything else
#   sherd::core    the stages and the pipeline (sherd/*.h, src/*.cpp)
#   sherd::report  what `sherd segment` writes about a result: the result
#                  set, the JSON, the pictures and pages (sherd/report/,
#                  src/report/), above io and core
#   sherd::eval    scores against ground truth, and calibration (sherd/eval/)
#   sherd::sherd   io, core and report: what a user of the library links
# Sources are globbed per folder so that adding a stage is adding a file;
# tests/check_layers.cmake keeps each folder's includes in its layer.
function(sherd_library target layer)
  add_library(${target} STATIC ${ARGN})
  add_library(sherd::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # sherd/version.h is generated from project()'s VERSION (below).
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:sherd_warnings>)
endfunction()
configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/sherd/version.h @ONLY)

file(GLOB SHERD_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
sherd_library(sherd_io io ${SHERD_IO_SOURCES})
target_link_libraries(sherd_io PUBLIC Eigen3::Eigen PRIVATE TBB::tbb fmt::fmt)

file(GLOB SHERD_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
sherd_library(sherd_core core ${SHERD_CORE_SOURCES})
target_link_libraries(sherd_core PUBLIC Eigen3::Eigen PRIVATE TBB::tbb fmt::fmt)

file(GLOB SHERD_REPORT_SOURCES CONFIGURE_DEPENDS src/report/*.cpp)
sherd_library(sherd_report report ${SHERD_REPORT_SOURCES})
target_link_libraries(sherd_report PUBLIC sherd_core sherd_io nlohmann_json::nlohmann_json
                      PRIVATE TBB::tbb fmt::fmt PNG::PNG ZLIB::ZLIB Freetype::Freetype)
target_compile_definitions(sherd_report PRIVATE SHERD_FONT_DIR="${SHERD_FONT_DIR}")
include(cmake/viewer.cmake)

# The target is sherd_lib (the file build/sherd is the CLI); others use sherd::sherd.
add_library(sherd_lib INTERFACE)
add_library(sherd::sherd ALIAS sherd_lib)
set_target_properties(sherd_lib PROPERTIES EXPORT_NAME sherd)
target_link_libraries(sherd_lib INTERFACE sherd_io sherd_core sherd_report)

# Ground truth. The evaluator and calibration (no extra dependencies) are
# sherd::eval; the synthetic fragment generator, the only user of OpenVDB, is
# sherd_synth and its own executable, so that neither the library's users
# nor the sherd command load OpenVDB (about 60 ms at every start). Only the
# former is installed.
file(GLOB SHERD_EVAL_SOURCES CONFIGURE_DEPENDS src/eval/*.cpp)
sherd_library(sherd_eval eval ${SHERD_EVAL_SOURCES})
target_link_libraries(sherd_eval PUBLIC sherd_core nlohmann_json::nlohmann_json
                      PRIVATE sherd_io sherd_report TBB::tbb fmt::fmt)
file(GLOB SHERD_SYNTH_SOURCES CONFIGURE_DEPENDS src/synth/*.cpp)
sherd_library(sherd_synth synth ${SHERD_SYNTH_SOURCES})
target_link_libraries(sherd_synth PUBLIC sherd_core PRIVATE OpenVDB::openvdb TBB::tbb fmt::fmt)

# The command-line tool, build/sherd.
file(GLOB SHERD_CLI_SOURCES CONFIGURE_DEPENDS apps/*.cpp)
add_executable(sherd_cli ${SHERD_CLI_SOURCES})
set_target_properties(sherd_cli PROPERTIES OUTPUT_NAME sherd RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(sherd_cli PRIVATE sherd::sherd sherd::eval TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
                      CLI11::CLI11 $<BUILD_INTERFACE:sherd_warnings>)

# build/sherd-synth, run by `sherd synth`.
add_executable(sherd_synth_cli apps/synth/main.cpp apps/synth/cmd_synth.cpp apps/huge_pages.cpp
               apps/parse_errors.cpp)
set_target_properties(sherd_synth_cli PROPERTIES OUTPUT_NAME sherd-synth RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(sherd_synth_cli PRIVATE apps)
target_link_libraries(sherd_synth_cli PRIVATE sherd::sherd sherd::synth TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
                      CLI11::CLI11 $<BUILD_INTERFACE:sherd_warnings>)

if(SHERD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHERD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SHERD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHERD_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS sherd_io sherd_core sherd_report sherd_lib sherd_eval EXPORT sherdTargets)
install(TARGETS sherd_cli sherd_synth_cli)
# synth.h goes with sherd_synth, which is not installed (OpenVDB).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN synth.h EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/sherd/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sherd)
install(EXPORT sherdTargets NAMESPACE sherd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sherd)
configure_package_config_file(cmake/sherdConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sherdConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sherd)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sherdConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sherdConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sherdConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sherd)
