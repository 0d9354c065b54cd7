# Checks the layering rules of docs/architecture.md on the source tree:
#   cmake -DSOURCE_DIR=<repository> -P check_layout.cmake
# Each rule names the files that break it; the script fails if any does.
cmake_minimum_required(VERSION 3.20)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_layout.cmake: give -DSOURCE_DIR=<repository>")
endif()
set(violations "")

# Appends to `violations` every line of the files matching `globs` that
# matches `regex`, with `rule` as the explanation.
function(forbid rule regex)
  set(globs ${ARGN})
  set(files "")
  foreach(glob ${globs})
    file(GLOB_RECURSE matched "${SOURCE_DIR}/${glob}")
    list(APPEND files ${matched})
  endforeach()
  set(found "")
  foreach(file ${files})
    file(STRINGS "${file}" lines REGEX "${regex}")
    foreach(line ${lines})
      if(line MATCHES "^[ \t]*//")  # comments may speak of flags and streams
        continue()
      endif()
      file(RELATIVE_PATH relative "${SOURCE_DIR}" "${file}")
      string(APPEND found "  ${relative}: ${line}\n")
    endforeach()
  endforeach()
  if(found)
    set(violations "${violations}${rule}:\n${found}" PARENT_SCOPE)
  endif()
endfunction()

set(core_layers core scene raycast field sources store)
set(core_files "")
foreach(layer ${core_layers})
  list(APPEND core_files "lib/include/guidefield/${layer}/*.h" "lib/src/${layer}/*")
endforeach()
list(APPEND core_files "lib/src/internal/*")

forbid("the core includes no viz, study, scenes, planner or CLI header"
  "#include \"(guidefield/(viz|study|scenes|planners|experiments)/|cli_util|commands|progress_bar)"
  ${core_files})
forbid("no public header includes a private one (or anything but guidefield/...)"
  "#include \"([^g]|g[^u])"
  "lib/include/*.h" "planners/include/*.h")
forbid("planners see the field only through FieldSource and ViewJudge (no evaluator, source or store)"
  "#include \"guidefield/(sources|store|study|viz|scenes|experiments)/|#include \"guidefield/field/(field|quality|slice)\\.h"
  "planners/include/guidefield/planners/*.h" "planners/src/planners/*")
forbid("the libraries name no command-line flag in a message"
  "\"([^\"]*[ (:])?--[a-z]"
  "lib/src/*.cpp" "lib/src/*.h" "lib/include/*.h" "planners/src/*" "planners/include/*.h")
forbid("the libraries print nothing (progress goes through ProgressCallback)"
  "std::cout|std::cerr|std::printf|[^n]printf\\(|fprintf\\(stdout|puts\\("
  "lib/src/*.cpp" "lib/include/*.h" "planners/src/*" "planners/include/*.h")

if(violations)
  message(FATAL_ERROR "layout rules broken:\n${violations}")
endif()
message(STATUS "layout rules hold")
