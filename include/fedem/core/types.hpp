#pragma once
/// Basic numeric types shared by every fedem module. SI units throughout.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstdint>

namespace fedem {

using Vec3 = Eigen::Vector3d;  ///< 3-vector, global frame unless a name says otherwise
using Mat3 = Eigen::Matrix3d;
using Index = std::int32_t;    ///< local index of a particle, contact, node or element
using GlobalId = std::int64_t; ///< identity that survives reordering and (later) domain splits

}  // namespace fedem
