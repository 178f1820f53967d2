#pragma once

namespace penumbra {

inline constexpr float Pi = 3.14159265358979323846f;
inline constexpr float InvPi = 0.31830988618379067154f;
inline constexpr float TwoPi = 6.28318530717958647692f;
inline constexpr float Inv2Pi = 0.15915494309189533577f;
inline constexpr float Inv4Pi = 0.07957747154594766788f;
inline constexpr float PiOver2 = 1.57079632679489661923f;
inline constexpr float OneMinusEpsilon = 0x1.fffffep-1f;

}  // namespace penumbra
