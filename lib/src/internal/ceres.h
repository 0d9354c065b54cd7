// Internal: Ceres and the Eigen parts guidefield uses, included with the
// warnings their headers raise under -Wall -Wextra -Wpedantic -Wshadow
// silenced — here only, so that our own code keeps every warning on.
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#pragma GCC diagnostic pop
