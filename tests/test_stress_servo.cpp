// The stress servo of a wall against closed forms: a proportional servo that must keep up
// with a receding particle holds a standing error of v k dt / (alpha A); with the feed-forward
// of its contacts' velocity it holds the target exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "model_fixtures.hpp"
#include "solve/cycle.hpp"

using namespace rj;

namespace {

constexpr double radius = 2e-3, area = 1e-5, target = 1e6, speed = 1.0;

// A particle moving steadily away from a platen (normal -z) that the servo presses on it.
Model receding_particle(double follow) {
  Model m;
  m.material = test::stiff_rock();
  const double kn = std::numbers::pi * radius * m.material.contact.modulus;
  const double overlap = target * area / kn;
  m.particles.add(Vec3::Zero(), radius, m.material.density);
  m.particles.flags[0] |= fixed_motion;
  m.particles.v[0] = Vec3(0, 0, -speed);
  Wall platen = Wall::plane("platen", Vec3(0, 0, radius - overlap), -Vec3::UnitZ());
  platen.area = area;
  platen.servo.active = true;
  platen.servo.target_stress = target;
  platen.servo.relaxation = 0.2;
  platen.servo.max_speed = 10.0 * speed;
  platen.servo.follow = follow;
  m.walls.push_back(platen);
  m.auto_timestep = false;
  m.dt = 1e-9;
  return m;
}

} // namespace

TEST(StressServo, ProportionalServoLagsByItsStandingError) {
  Model m = receding_particle(0.0);
  cycle(m, 2000);
  const double kn = std::numbers::pi * radius * m.material.contact.modulus;
  // The wall keeps pace with the particle only while alpha (error A) / (k dt) equals v.
  const double lag = speed * kn * m.dt / (0.2 * area);
  EXPECT_NEAR(target - m.walls[0].normal_stress(), lag, 1e-6 * lag);
  EXPECT_NEAR(m.walls[0].velocity.z(), -speed, 1e-9 * speed);
}

TEST(StressServo, FeedForwardHoldsTheTargetOnARecedingParticle) {
  Model m = receding_particle(1.0);
  cycle(m, 2000);
  EXPECT_NEAR(m.walls[0].contact_speed, speed, 1e-12 * speed);
  EXPECT_NEAR(m.walls[0].normal_stress(), target, 1e-9 * target);
  EXPECT_NEAR(m.walls[0].velocity.z(), -speed, 1e-9 * speed);
}
