// SPDX-License-Identifier: GPL-2.0-or-later
// Collision filter groups of the simulator (internal). Bullet filters both ways:
// (a.group & b.mask) && (b.group & a.mask). Sensor rays use kRay and accept only kTarget; the
// arm's colliders accept only kTarget (or nothing), so a sensor never sees the arm.
#pragma once

namespace vpSimCollision
{
constexpr int kRobot = 1 << 8;
constexpr int kTarget = 1 << 9;
constexpr int kRay = 1 << 10;
}  // namespace vpSimCollision
