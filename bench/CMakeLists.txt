# Speed benchmark: a generator of fragment-like meshes; bench/run_speed.sh
# times `sherd segment` on them as whole processes.
add_executable(sherd_bench_fragment make_fragment.cpp)
target_link_libraries(sherd_bench_fragment PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_fragment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Quality benchmark on labelled synthetic fragments (see bench/README.md).
add_executable(sherd_bench_quality quality.cpp)
target_link_libraries(sherd_bench_quality PRIVATE sherd::sherd sherd::eval fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_quality PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Real scans made finer with noise of fixed size, for the resolution sweep.
add_executable(sherd_bench_subdivide subdivide.cpp)
target_link_libraries(sherd_bench_subdivide PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_subdivide PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Speed of the pictures (--render, --html) on one mesh, with the allocator
# set up as the CLI sets it (huge pages, memory kept after free).
add_executable(sherd_bench_render render.cpp ../apps/huge_pages.cpp)
target_link_libraries(sherd_bench_render PRIVATE sherd::sherd fmt::fmt sherd_warnings)
set_target_properties(sherd_bench_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# PCL's region growing on the same meshes, for "sherd against PCL region
# growing" in bench/README.md (bench/run_pcl.sh). Built only where PCL is
# installed (Debian's libpcl-dev, which the script installs); nothing else
# needs PCL, and CI does not install it.
option(SHERD_BENCH_PCL "Build sherd_bench_pcl_region_growing when PCL is found" ON)
if(SHERD_BENCH_PCL)
  # PCL's config looks for VTK (optional for these components); Debian's VTK
  # config then fails on a missing MPI::MPI_C target. The runner needs no VTK.
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
  find_package(PCL 1.10 QUIET COMPONENTS common features segmentation search kdtree)
  if(PCL_FOUND)
    add_executable(sherd_bench_pcl_region_growing pcl_region_growing.cpp)
    # PCL's headers are not clean under sherd's warnings: included as system headers.
    target_include_directories(sherd_bench_pcl_region_growing SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(sherd_bench_pcl_region_growing PRIVATE ${PCL_DEFINITIONS})
    # Only the libraries it uses: PCL_LIBRARIES brings VTK and the rest, whose
    # loading would count against PCL's whole-process time.
    target_link_libraries(sherd_bench_pcl_region_growing PRIVATE sherd::sherd pcl_common pcl_kdtree pcl_search
                          pcl_features pcl_segmentation sherd_warnings)
    target_link_options(sherd_bench_pcl_region_growing PRIVATE LINKER:--as-needed)
    set_target_properties(sherd_bench_pcl_region_growing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    message(STATUS "PCL ${PCL_VERSION} found: building sherd_bench_pcl_region_growing")
  endif()
endif()
