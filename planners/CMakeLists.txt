# Planners: everything that moves a visitor (Eq. 4-5 guidance, look-ahead and
# offline optimisation, motion through walls, virtual users, simulation).
# They see Phi only through gf::FieldSource and walls only through the ray
# caster. Experiments (the paper's pictures, batches, comparisons) are a
# target of their own on top of planners and viz.
file(GLOB GF_PLANNER_SOURCES CONFIGURE_DEPENDS src/planners/*.cpp)
add_library(guidefield_planners ${GF_PLANNER_SOURCES})
gf_library(guidefield_planners planners)
target_link_libraries(guidefield_planners PUBLIC guidefield PRIVATE TBB::tbb Ceres::ceres
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

file(GLOB GF_EXPERIMENT_SOURCES CONFIGURE_DEPENDS src/experiments/*.cpp)
add_library(guidefield_experiments ${GF_EXPERIMENT_SOURCES})
gf_library(guidefield_experiments experiments)
target_link_libraries(guidefield_experiments PUBLIC guidefield_planners PRIVATE guidefield_viz TBB::tbb
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
