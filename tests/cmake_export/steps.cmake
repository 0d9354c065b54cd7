# The steps of the installed-package test (tests/CMakeLists.txt, cmake_export.*):
#   cmake -DSTEP=install -DBUILD_DIR=B -DPREFIX=P [-DCONFIG=C] -P steps.cmake
#   cmake -DSTEP=configure -DPREFIX=P -DCONSUMER_DIR=D -DGENERATOR=G -DCXX=C -DBUILD_TYPE=T [-DSANITIZE=S] -P steps.cmake
#   cmake -DSTEP=build -DCONSUMER_DIR=D -P steps.cmake
#   cmake -DSTEP=subdirectory -DSOURCE_DIR=GUIDEFIELD -DCONSUMER_DIR=D -DGENERATOR=G -DCXX=C -DBUILD_TYPE=T -P steps.cmake
#   cmake -DSTEP=scene -DPREFIX=P -DSCENE_DIR=S -P steps.cmake      (the installed tool)
#   cmake -DSTEP=evaluate|evaluate_bad_args|walk -DCONSUMER_DIR=D [-DSCENE_DIR=S] -P steps.cmake
cmake_minimum_required(VERSION 3.20)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE ";" " " command "${ARGN}")
  message("$ ${command}\n${out}${err}")
  set(run_rc "${rc}" PARENT_SCOPE)
  set(run_out "${out}" PARENT_SCOPE)
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

function(must_run)
  run(${ARGN})
  if(NOT run_rc STREQUAL "0")
    message(FATAL_ERROR "failed (${run_rc})")
  endif()
  set(run_out "${run_out}" PARENT_SCOPE)
endfunction()

# The number after `label` in `text`, which must lie in [low, high].
function(expect_number text label low high)
  if(NOT text MATCHES "${label} +(-?[0-9]+(\\.[0-9]*)?([eE][-+]?[0-9]+)?)")
    message(FATAL_ERROR "no number after '${label}'")
  endif()
  set(value "${CMAKE_MATCH_1}")
  if(value LESS low OR value GREATER high)
    message(FATAL_ERROR "${label} ${value}: not in [${low}, ${high}]")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  if(CONFIG)
    must_run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --config ${CONFIG})
  else()
    must_run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
  endif()
  foreach(file bin/guidefield include/guidefield/field/field.h include/guidefield/planners/guidance.h
          lib/cmake/guidefield/guidefieldConfig.cmake lib/cmake/guidefield/guidefieldConfigVersion.cmake
          lib/cmake/guidefield/guidefieldTargets.cmake)
    if(NOT EXISTS ${PREFIX}/${file})
      message(FATAL_ERROR "not installed: ${file}")
    endif()
  endforeach()
  file(GLOB_RECURSE private ${PREFIX}/include/*internal*)
  if(private)
    message(FATAL_ERROR "private headers installed: ${private}")
  endif()
elseif(STEP STREQUAL "configure")
  file(REMOVE_RECURSE ${CONSUMER_DIR})
  # An installed sanitizer build (GF_SANITIZE) needs the sanitizer's runtime
  # in the programs that link it.
  set(sanitize_flags)
  if(SANITIZE)
    set(sanitize_flags "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE} -fno-omit-frame-pointer"
                       "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
  endif()
  must_run(${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${CONSUMER_DIR} -G ${GENERATOR}
           -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX}
           ${sanitize_flags})
elseif(STEP STREQUAL "subdirectory")
  file(REMOVE_RECURSE ${CONSUMER_DIR})
  must_run(${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/subdirectory -B ${CONSUMER_DIR} -G ${GENERATOR}
           -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DGF_SOURCE_DIR=${SOURCE_DIR}
           -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
           -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON)
elseif(STEP STREQUAL "build")
  must_run(${CMAKE_COMMAND} --build ${CONSUMER_DIR} --parallel 2)
elseif(STEP STREQUAL "scene")
  file(REMOVE_RECURSE ${SCENE_DIR})
  must_run(${PREFIX}/bin/guidefield scene bathhouse --out ${SCENE_DIR})
elseif(STEP STREQUAL "evaluate")
  # Scene 1's start pose, with the default (analytic) gradient, central
  # differences and surrogate L.
  foreach(method analytic direct-fd local)
    must_run(${CONSUMER_DIR}/evaluate_phi ${SCENE_DIR}/scene.json 3.7 4.2 225 ${method})
    expect_number("${run_out}" "phi" 0 1)
    expect_number("${run_out}" "texture" 0 43)
    expect_number("${run_out}" "dphi/dx" -1e6 1e6)
    expect_number("${run_out}" "dphi/dy" -1e6 1e6)
    expect_number("${run_out}" "dphi/dtheta" -1e6 1e6)
  endforeach()
elseif(STEP STREQUAL "evaluate_bad_args")
  # Each mistake: a non-zero exit and one line on stderr.
  foreach(args "" "${SCENE_DIR}/scene.json;3.7;north;225" "${SCENE_DIR}/scene.json;3.7;4.2;225;steepest"
          "${SCENE_DIR}/missing.json;3.7;4.2;225")
    run(${CONSUMER_DIR}/evaluate_phi ${args})
    string(REGEX MATCHALL "\n" newlines "${run_err}")
    list(LENGTH newlines lines)
    if(run_rc STREQUAL "0" OR NOT lines EQUAL 1 OR NOT run_out STREQUAL "")
      message(FATAL_ERROR "expected a failure with one line on stderr, got exit ${run_rc}, ${lines} lines")
    endif()
  endforeach()
elseif(STEP STREQUAL "walk")
  # On a scene file if SCENE_DIR is given, else on the built-in bathhouse.
  if(SCENE_DIR)
    must_run(${CONSUMER_DIR}/walk_scene1 ${SCENE_DIR}/scene.json)
  else()
    must_run(${CONSUMER_DIR}/walk_scene1)
  endif()
  expect_number("${run_out}" "mean phi with guidance" 0 1)
  expect_number("${run_out}" "mean phi without guidance" 0 1)
else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()
