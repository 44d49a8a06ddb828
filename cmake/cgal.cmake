# cmake/cgal.cmake: the CGAL shim (uf_cgal, the only C++ in the project: stages/cgal/) and its
# test.  The shim is compiled -O2 without -g and without NDEBUG (CGAL's preconditions throw,
# and the shim turns the exceptions into errors); CXX is enabled here only.
enable_language(CXX)
find_package(CGAL REQUIRED)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
foreach(cfg DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
  set(CMAKE_CXX_FLAGS_${cfg} "-O2")
endforeach()

add_library(uf_cgal STATIC stages/cgal/cgal_shim.cpp)
target_include_directories(uf_cgal PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(uf_cgal PRIVATE -O2 -Wall -Wno-deprecated-declarations)
target_link_libraries(uf_cgal PRIVATE CGAL::CGAL PUBLIC uf_base stdc++ ${MATH_LIBRARY})
