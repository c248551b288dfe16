// constants.h -- named physical and mathematical constants, SI units.
#ifndef GRANULAR_COMMON_CONSTANTS_H_
#define GRANULAR_COMMON_CONSTANTS_H_

namespace granular {

inline constexpr double kPi = 3.14159265358979323846264338327950288;
inline constexpr double kDegreesToRadians = kPi / 180.0;
// Standard gravity [m/s^2]; the thesis uses g = 9.81 m/s^2.
inline constexpr double kStandardGravity = 9.81;

}  // namespace granular

#endif  // GRANULAR_COMMON_CONSTANTS_H_
