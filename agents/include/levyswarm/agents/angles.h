#pragma once
// Angles shared by the world's sensor models and the controller (one definition).

namespace levyswarm {

/// The angle a, in radians, wrapped to (-pi, pi]. Exact for |a| <= 3 pi (one subtraction of
/// 2 pi, Sterbenz); beyond, by fmod.
double wrap_angle(double a);

}  // namespace levyswarm
