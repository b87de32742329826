# libFuzzer targets for the mesh readers, one per format: ply_fuzz, obj_fuzz,
# off_fuzz, stl_fuzz (fuzz/run_fuzzers.sh builds and runs them). They need
# clang: CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSHERD_BUILD_FUZZ=ON.
# The reader sources are compiled with the fuzzer's coverage instrumentation
# and AddressSanitizer + UndefinedBehaviorSanitizer, instead of linking the
# uninstrumented sherd library.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SHERD_BUILD_FUZZ needs clang: configure with CC=clang CXX=clang++")
endif()

file(GLOB SHERD_READER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/read_*.cpp)
set(SHERD_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# The readers, instrumented once and shared by every target.
add_library(sherd_readers_fuzz OBJECT ${SHERD_READER_SOURCES})
target_compile_features(sherd_readers_fuzz PUBLIC cxx_std_20)
target_include_directories(sherd_readers_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(sherd_readers_fuzz PUBLIC ${SHERD_FUZZ_FLAGS} -g)
target_link_options(sherd_readers_fuzz PUBLIC ${SHERD_FUZZ_FLAGS})
# TBB: the readers judge triangles in parallel (read_mesh.cpp).
target_link_libraries(sherd_readers_fuzz PUBLIC Eigen3::Eigen fmt::fmt TBB::tbb PRIVATE sherd_warnings)

add_custom_target(fuzzers)
foreach(format ply obj off stl)
  add_executable(${format}_fuzz read_mesh_fuzz.cpp)
  target_compile_definitions(${format}_fuzz PRIVATE SHERD_FUZZ_NAME="fuzz.${format}")
  target_link_libraries(${format}_fuzz PRIVATE sherd_readers_fuzz sherd_warnings)
  add_dependencies(fuzzers ${format}_fuzz)
endforeach()
