# Checks the layering rules of docs/architecture.md on a source tree:
#   cmake -DSOURCE_DIR=<repository> [-DEXPECT_EVERY_RULE_BROKEN=ON] -P check_layout.cmake
# Each rule names the lines that break it; the script fails if any does, or
# if a rule found no file to read (a moved folder must not make it pass).
# tests/layout/violations/ is a small tree that breaks every rule: the test
# suite runs this script on it with EXPECT_EVERY_RULE_BROKEN, which passes
# only if each rule, on its own, found what it is there to find.
cmake_minimum_required(VERSION 3.20)
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_layout.cmake: give -DSOURCE_DIR=<repository>")
endif()
set(violations "")
set(rules_run "")
set(rules_broken "")
set(exempt "")  # files a rule skips (set just before that rule)

# Appends to `violations` every non-comment line of the files matching the
# globs (relative to SOURCE_DIR) that matches `regex`.
function(forbid rule regex)
  set(files "")
  foreach(glob ${ARGN})
    file(GLOB_RECURSE matched "${SOURCE_DIR}/${glob}")
    list(APPEND files ${matched})
  endforeach()
  set(rules_run ${rules_run} "${rule}" PARENT_SCOPE)
  if(NOT files)
    set(violations "${violations}${rule}:\n  no file matches ${ARGN}\n" PARENT_SCOPE)
    return()
  endif()
  set(found "")
  foreach(file ${files})
    file(RELATIVE_PATH relative "${SOURCE_DIR}" "${file}")
    if(relative IN_LIST exempt)
      continue()
    endif()
    file(STRINGS "${file}" lines REGEX "${regex}")
    foreach(line ${lines})
      if(line MATCHES "^[ \t]*//")  # comments may speak of flags and streams
        continue()
      endif()
      string(APPEND found "  ${relative}: ${line}\n")
    endforeach()
  endforeach()
  if(found)
    set(violations "${violations}${rule}:\n${found}" PARENT_SCOPE)
    set(rules_broken ${rules_broken} "${rule}" PARENT_SCOPE)
  endif()
endfunction()

set(include "#[ \t]*include[ \t]*[\"<]")
set(core_files "")
foreach(layer core scene raycast field sources store)
  list(APPEND core_files "lib/include/guidefield/${layer}/*.h" "lib/src/${layer}/*")
endforeach()
list(APPEND core_files "lib/src/internal/*")

forbid("the core includes no viz, study, scenes, planner or CLI header"
  "${include}(guidefield/(viz|render|study|scenes|planners|experiments)/|cli_util|commands|progress_bar)"
  ${core_files})
forbid("no public header includes a private one (only guidefield/... in quotes)"
  "#[ \t]*include[ \t]*(\"([^g]|g[^u])|<(guidefield/)?(internal|scene/io|field/quality_kernel|field/fast_acos|field/view_gradient)[/.])"
  "lib/include/*.h" "planners/include/*.h")
forbid("planners see the field only through FieldSource and ViewJudge (no evaluator, source or store)"
  "${include}guidefield/(sources|store|study|viz|render|scenes|experiments)/|${include}guidefield/field/(field|quality|slice)\\.h"
  "planners/include/guidefield/planners/*.h" "planners/src/planners/*")
forbid("outside lib/src, only internal/ of lib's private sources is included"
  "${include}(core|scene|raycast|field|sources|store|viz|render|study|scenes)/"
  "planners/src/*" "apps/*.cpp" "apps/*.h" "bench/*" "examples/*")
forbid("the libraries name no command-line flag in a message"
  "\"([^\"]*[^-A-Za-z0-9\"])?--[a-z]"
  "lib/src/*.cpp" "lib/src/*.h" "lib/include/*.h" "planners/src/*" "planners/include/*.h")
forbid("the libraries print nothing (progress goes through ProgressCallback)"
  "std::cout|std::cerr|std::clog|std::printf|[^n]printf\\(|fprintf\\(stdout|puts\\(|perror\\("
  "lib/src/*.cpp" "lib/include/*.h" "planners/src/*" "planners/include/*.h")
# GF_CHECK's own message on abort is the one exception to the rule above.
set(exempt lib/src/internal/check.h)
forbid("the libraries print nothing (headers)"
  "std::cout|std::cerr|std::clog|std::printf|[^n]printf\\(|fprintf\\(stdout|puts\\(|perror\\("
  "lib/src/*.h")

if(EXPECT_EVERY_RULE_BROKEN)
  foreach(rule ${rules_run})
    if(NOT rule IN_LIST rules_broken)
      message(FATAL_ERROR "the rule \"${rule}\" found nothing in a tree made to break it")
    endif()
  endforeach()
  message(STATUS "every rule caught its violation")
  return()
endif()
if(violations)
  message(FATAL_ERROR "layout rules broken:\n${violations}")
endif()
message(STATUS "layout rules hold")
