// SPDX-License-Identifier: Apache-2.0
// The settings of the simulated physics, as plain data (no Bullet): the
// fixed step and contact solver, and how the robot as built differs from its
// description. The Bullet world and the robot body take them.
#pragma once

namespace driftlab {

// Dantzig solves each step's constraints (hinges, motors, contacts) as one
// mixed LCP, exactly: a robot at rest stays at rest and both wheels see the
// same solver. The iterative sequential-impulse solver leaves a residual that
// makes a parked Pioneer creep about 6 cm a minute at 10 iterations and
// favours one wheel over the other (measured); it is kept for comparison.
enum class ConstraintSolverKind { kDantzig, kSequentialImpulse };

struct PhysicsSettings {
  double step_s = 0.005;       // fixed simulation step
  int solver_iterations = 10;  // sequential-impulse iterations (also Dantzig's fallback)
  ConstraintSolverKind solver = ConstraintSolverKind::kDantzig;
  double gravity_m_s2 = 9.81;
};

// How the simulated robot differs from its nominal description (§1.4.1's
// systematic errors): worn or mismatched tyres, a wrong axle length.
struct RobotBuildErrors {
  double left_wheel_radius_scale = 1.0;
  double right_wheel_radius_scale = 1.0;
  double wheel_separation_scale = 1.0;
};

}  // namespace driftlab
