# Checks that every layer of the library includes only from its own layer
# and those below it (the layers are listed in CMakeLists.txt):
#   io      (include/sherd/io, src/io): sherd/mesh.h, sherd/errors.h, sherd/io/,
#           and its own private headers; nothing of the pipeline or above
#   core    (include/sherd/*.h, src/*.cpp): not sherd/io/, sherd/report/, sherd/eval/
#   report  (include/sherd/report, src/report): not sherd/eval/
# Quoted includes without a folder ("readers.h") must be a file beside the
# one including it, so that a private header of another layer cannot come
# in under a bare name either.
#
#   cmake -DROOT=<source tree> -P check_layers.cmake       fails listing every offending include
#   cmake -DSELF_TEST=<scratch folder> -P check_layers.cmake
#       writes a tree whose reader includes sherd/pipeline.h and a report
#       header, runs the check on it and fails unless the check names both.

if(DEFINED SELF_TEST)
  file(REMOVE_RECURSE ${SELF_TEST})
  file(WRITE ${SELF_TEST}/include/sherd/mesh.h "#pragma once\n")
  file(WRITE ${SELF_TEST}/src/io/readers.h "#pragma once\n#include \"sherd/mesh.h\"\n")
  file(WRITE ${SELF_TEST}/src/io/read_bad.cpp
       "#include \"readers.h\"\n#include \"sherd/errors.h\"\n#include <sherd/pipeline.h>\n"
       "  #  include \"sherd/report/write_result.h\"\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${SELF_TEST} -P ${CMAKE_CURRENT_LIST_FILE}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(status EQUAL 0)
    message(FATAL_ERROR "the layer check passed a reader that includes the pipeline:\n${out}")
  endif()
  foreach(expected "read_bad.cpp:3: <sherd/pipeline.h>" "read_bad.cpp:4: \"sherd/report/write_result.h\"")
    string(FIND "${out}" "${expected}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the layer check did not name ${expected}:\n${out}")
    endif()
  endforeach()
  foreach(allowed "readers.h" "sherd/errors.h")
    string(FIND "${out}" "\"${allowed}\"" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "the layer check refused the allowed include ${allowed}:\n${out}")
    endif()
  endforeach()
  message(STATUS "the layer check fails on a reader that includes the pipeline, as it should")
  return()
endif()

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P check_layers.cmake")
endif()

set(problems "")

# Appends to `problems` every include of `file` that `allowed_regex` does
# not match (or that `forbidden_regex` matches); the regexes see the name
# with its quotes or angle brackets.
function(check_file file layer allowed_regex forbidden_regex)
  # One list item per line: the characters that CMake lists treat
  # specially (; [ ] \) are blanked first, so that line numbers hold.
  file(READ ${file} text)
  string(REGEX REPLACE "[][;\\]" " " text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  get_filename_component(folder ${file} DIRECTORY)
  file(RELATIVE_PATH shown ${ROOT} ${file})
  set(number 0)
  set(found "")
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*([\"<][^\">]+[\">])")
      continue()
    endif()
    set(name ${CMAKE_MATCH_1})
    set(bad OFF)
    if(name MATCHES "^\"[^/]+\"$")
      # A bare quoted name: a private header beside the file.
      string(REGEX REPLACE "^\"(.*)\"$" "\\1" bare ${name})
      if(NOT EXISTS ${folder}/${bare})
        set(bad ON)
      endif()
    elseif(name MATCHES "^[\"<]sherd/")
      if(NOT allowed_regex STREQUAL "" AND NOT name MATCHES "${allowed_regex}")
        set(bad ON)
      endif()
      if(NOT forbidden_regex STREQUAL "" AND name MATCHES "${forbidden_regex}")
        set(bad ON)
      endif()
    endif()
    if(bad)
      string(APPEND found "  ${shown}:${number}: ${name} (${layer})\n")
    endif()
  endforeach()
  set(problems "${problems}${found}" PARENT_SCOPE)
endfunction()

file(GLOB io_files ${ROOT}/include/sherd/io/*.h ${ROOT}/src/io/*.h ${ROOT}/src/io/*.cpp)
foreach(file IN LISTS io_files)
  check_file(${file} "io may include only sherd/mesh.h, sherd/errors.h and sherd/io/"
             "^[\"<]sherd/(mesh\\.h|errors\\.h|io/[^/]+)[\">]$" "")
endforeach()

file(GLOB core_files ${ROOT}/include/sherd/*.h ${ROOT}/src/*.cpp ${ROOT}/src/*.h)
foreach(file IN LISTS core_files)
  check_file(${file} "core may not include io, report or eval" "" "^[\"<]sherd/(io|report|eval)/")
endforeach()

file(GLOB report_files ${ROOT}/include/sherd/report/*.h ${ROOT}/src/report/*.h ${ROOT}/src/report/*.cpp)
foreach(file IN LISTS report_files)
  check_file(${file} "report may not include eval" "" "^[\"<]sherd/eval/")
endforeach()

list(LENGTH io_files io_count)
if(io_count EQUAL 0)
  message(FATAL_ERROR "no io files under ${ROOT}: is ROOT the source tree?")
endif()
if(NOT problems STREQUAL "")
  message(FATAL_ERROR "includes that run up the layers:\n${problems}")
endif()
message(STATUS "layers include only downwards")
