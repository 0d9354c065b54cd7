# A project outside guidefield that uses its installed package as a library
# user would: find_package(guidefield) and the guidefield:: targets, nothing
# from guidefield's source tree but the example programs' sources. The test
# suite (tests/CMakeLists.txt, cmake_export.*) installs guidefield into an
# empty prefix, builds this project against it and runs what it built.
#   cmake -S tests/cmake_export -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.20)
project(guidefield_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(guidefield 0.1 REQUIRED COMPONENTS planners scenes)

# The examples, exactly as README's "Use it as a library" links them.
set(GF_EXAMPLES ${CMAKE_CURRENT_SOURCE_DIR}/../../examples)
add_executable(evaluate_phi ${GF_EXAMPLES}/evaluate_phi.cpp)
target_link_libraries(evaluate_phi PRIVATE guidefield::guidefield)
add_executable(walk_scene1 ${GF_EXAMPLES}/walk_scene1.cpp)
target_link_libraries(walk_scene1 PRIVATE guidefield::guidefield guidefield::planners guidefield::scenes)

# Every installed header is a public guidefield header that includes only
# guidefield's, GLM's and the standard library's headers: nothing private
# (internal/) and no dependency that the package's config does not find for
# its users. (That each one compiles alone is checked in guidefield's own
# build: guidefield_header_check in tests/CMakeLists.txt.)
get_target_property(GF_INCLUDE_DIR guidefield::guidefield INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE GF_HEADERS RELATIVE ${GF_INCLUDE_DIR} ${GF_INCLUDE_DIR}/*)
foreach(header ${GF_HEADERS})
  if(NOT header MATCHES "^guidefield/[a-z_]+/[a-z_0-9]+\\.h$" OR header MATCHES "internal")
    message(SEND_ERROR "installed: ${header}: not a public guidefield header")
  endif()
  file(STRINGS ${GF_INCLUDE_DIR}/${header} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${includes})
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*(\"guidefield/[a-z_]+/[a-z_0-9]+\\.h\"|<glm/[a-z_0-9/]+\\.hpp>|<[a-z_]+>)")
      message(SEND_ERROR "${header}: includes what an installed header may not: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH GF_HEADERS count)
if(count LESS 40)
  message(SEND_ERROR "only ${count} headers installed in ${GF_INCLUDE_DIR}")
endif()
