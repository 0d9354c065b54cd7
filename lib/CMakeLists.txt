# libguidefield: everything from scene files up to the field sources.
add_library(guidefield
  src/bathhouse.cpp
  src/binary_io.cpp
  src/cache.cpp
  src/camera.cpp
  src/chart.cpp
  src/colormap.cpp
  src/direct_field.cpp
  src/field.cpp
  src/field_source.cpp
  src/field_store.cpp
  src/files.cpp
  src/fingerprint.cpp
  src/finite_difference.cpp
  src/global_surrogate.cpp
  src/gradient_study.cpp
  src/grid.cpp
  src/heatmap.cpp
  src/image.cpp
  src/json_util.cpp
  src/local_surrogate.cpp
  src/mesh.cpp
  src/mesh_validate.cpp
  src/progress.cpp
  src/quality.cpp
  src/quality_kernel.cpp
  src/raycaster.cpp
  src/reference.cpp
  src/report.cpp
  src/sampling.cpp
  src/scene.cpp
  src/slice.cpp
  src/view.cpp
  src/visibility.cpp
  src/walkable.cpp
)
add_library(guidefield::guidefield ALIAS guidefield)
target_include_directories(guidefield
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(guidefield
  PUBLIC glm::glm
  PRIVATE gf_warnings embree Ceres::ceres OpenMeshCore OpenMeshTools flann::flann_cpp
          TBB::tbb nlohmann_json::nlohmann_json stb::stb)
# OpenMesh's headers want _USE_MATH_DEFINES on some platforms; harmless here.
target_compile_definitions(guidefield PRIVATE _USE_MATH_DEFINES)
set_target_properties(guidefield PROPERTIES POSITION_INDEPENDENT_CODE ON)
