# tests/tools/check_layout.cmake: the layout's rules, as a test (layout_test):
#   - no file under stages/core or stages/cgal includes an engine or a stage header: kernels
#     see only base/ (the error value, the number spelling), each other and third-party headers;
#   - no file under base/ includes anything of the project outside base/;
#   - no file under engine/ includes a stage or kernel header (the engine knows no geometry),
#     but engine/main.c, the executable's composition root.
# Run: cmake -DSRC=<source dir> -P tests/tools/check_layout.cmake
set(bad "")
# forbid(FILES... REGEX re): every #include line of FILES matching re is a violation
function(forbid)
  cmake_parse_arguments(F "" "REGEX" "FILES" ${ARGN})
  foreach(f ${F_FILES})
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"${F_REGEX}")
    foreach(l ${lines})
      file(RELATIVE_PATH rel ${SRC} ${f})
      list(APPEND bad "${rel}: ${l}")
    endforeach()
  endforeach()
  set(bad "${bad}" PARENT_SCOPE)
endfunction()

file(GLOB_RECURSE kernels ${SRC}/stages/core/*.c ${SRC}/stages/core/*.h ${SRC}/stages/cgal/*.cpp ${SRC}/stages/cgal/*.h)
file(GLOB_RECURSE base ${SRC}/base/*.c ${SRC}/base/*.h)
file(GLOB engine ${SRC}/engine/*.c ${SRC}/engine/*.h)
list(FILTER engine EXCLUDE REGEX "/engine/main\\.c$")
list(LENGTH kernels n)
if(n LESS 50)
  message(FATAL_ERROR "layout_test: found only ${n} kernel files under '${SRC}/stages/core': wrong SRC?")
endif()
forbid(FILES ${kernels} REGEX "(engine/|stages/glue/|stages/[a-z_]+\\.h)")
forbid(FILES ${base} REGEX "(engine|stages|tests)/")
forbid(FILES ${engine} REGEX "stages/")
if(bad)
  string(REPLACE ";" "\n  " text "${bad}")
  message(FATAL_ERROR "layout_test: includes across the layers (kernels and base never see the engine, the engine never sees the stages):\n  ${text}")
endif()
message(STATUS "layout_test: ${n} kernel files, base/ and engine/ include nothing across their layer")
