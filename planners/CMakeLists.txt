# Planners: everything that moves a visitor (Eq. 4-5 guidance, virtual users,
# and, from issue 5 on, look-ahead and offline optimisation). They see the
# field only through gf::FieldSource and cast no ray themselves (the motion
# model asks lib's Raycaster about walls).
add_library(guidefield_planners
  src/comparison.cpp
  src/experiment.cpp
  src/guidance.cpp
  src/lookahead.cpp
  src/offline.cpp
  src/motion.cpp
  src/scenario.cpp
  src/simulation.cpp
)
target_include_directories(guidefield_planners PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(guidefield_planners PRIVATE ${CMAKE_SOURCE_DIR}/lib/src)
target_link_libraries(guidefield_planners PUBLIC guidefield PRIVATE gf_warnings TBB::tbb nlohmann_json::nlohmann_json Ceres::ceres)
