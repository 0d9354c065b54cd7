# The libraries up to the field sources, one target per job:
#   guidefield           core, scene, raycast, field, sources, store (+ the private internal/)
#   guidefield_scenes    the built-in reference scene
#   guidefield_viz       pictures: PNG images, heatmaps, gnuplot charts
#   guidefield_render    what the visitor sees: view-dependent texture mapping, true views, image error
#   guidefield_study     the accuracy reference and the speed-accuracy study
# The core links none of the others; headers live in include/guidefield/<layer>/,
# sources mirror them in src/<layer>/.

# Build-only: the project's private helpers (src/internal/: checks, the one
# file writer, binary container, hash, JSON and number parsing, progress
# counting). Every target of this project may use them; they are never
# installed, and no public header includes one.
add_library(guidefield_internal INTERFACE)
target_include_directories(guidefield_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# One library of the package: its guidefield:: name, include path, private
# helpers, warnings, and its place in the installed export set.
function(gf_library target export_name)
  # A shared build is libguidefield*.so.0.1: SameMinorVersion compatibility.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  add_library(guidefield::${export_name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:guidefield_internal> $<BUILD_INTERFACE:gf_warnings>)
  install(TARGETS ${target} EXPORT guidefieldTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

file(GLOB GF_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/scene/*.cpp src/scene/io/*.cpp src/raycast/*.cpp src/field/*.cpp src/sources/*.cpp src/store/*.cpp
  src/internal/*.cpp)
add_library(guidefield ${GF_CORE_SOURCES})
gf_library(guidefield guidefield)
target_link_libraries(guidefield
  PUBLIC glm::glm
  PRIVATE embree Ceres::ceres OpenMeshCore OpenMeshTools flann::flann_cpp TBB::tbb
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# OpenMesh's headers want _USE_MATH_DEFINES on some platforms; harmless here.
target_compile_definitions(guidefield PRIVATE _USE_MATH_DEFINES)

file(GLOB GF_VIZ_SOURCES CONFIGURE_DEPENDS src/viz/*.cpp)
add_library(guidefield_viz ${GF_VIZ_SOURCES})
gf_library(guidefield_viz viz)
target_link_libraries(guidefield_viz PUBLIC guidefield PRIVATE $<BUILD_INTERFACE:stb::stb>)

file(GLOB GF_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
add_library(guidefield_render ${GF_RENDER_SOURCES})
gf_library(guidefield_render render)
target_link_libraries(guidefield_render PUBLIC guidefield guidefield_viz PRIVATE TBB::tbb)

file(GLOB GF_SCENES_SOURCES CONFIGURE_DEPENDS src/scenes/*.cpp)
add_library(guidefield_scenes ${GF_SCENES_SOURCES})
gf_library(guidefield_scenes scenes)
target_link_libraries(guidefield_scenes PUBLIC guidefield guidefield_render
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

file(GLOB GF_STUDY_SOURCES CONFIGURE_DEPENDS src/study/*.cpp)
add_library(guidefield_study ${GF_STUDY_SOURCES})
gf_library(guidefield_study study)
target_link_libraries(guidefield_study PUBLIC guidefield guidefield_render PRIVATE guidefield_viz TBB::tbb
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
