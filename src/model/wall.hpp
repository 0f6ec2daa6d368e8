#pragma once
// Rigid walls: infinite planes, finite rectangles, or the curved jaws of a Brazilian test,
// moved kinematically or by a stress servo. Particles touch a wall on the side its normal
// points to.
#include <string>

#include "contact/vec.hpp"

namespace rj {

struct StressServo {
  bool active = false;
  double target_stress = 0.0; // Pa, compression positive, on the wall's area
  double relaxation = 0.5;    // fraction of the stress error removed per step (PFC's alpha)
  double max_speed = 1.0;     // m/s, cap on the servo velocity
  // Integral action: a wall that must keep moving to hold its stress (a dilating joint under
  // the platen) needs a standing error under a purely proportional servo; the drift velocity
  // integrates the proportional one with this gain per step (0: off).
  double integral_gain = 0.0;
  double drift = 0.0; // m/s along the normal
  // Feed-forward: the wall also moves with this fraction of the velocity of the particles it
  // touches (their stiffness-weighted mean along its normal), so the stress error closes
  // against the stiffness of its own contacts rather than of the whole specimen behind them:
  // a platen on a dilating joint rises with the block instead of lagging it. Below 1, the
  // rest of the proportional servo still damps the specimen's bounce against the wall.
  double follow = 0.0;
};

struct Wall {
  std::string name;
  Vec3 point = Vec3::Zero();    // a point on the plane; the rectangle's centre when finite
  Vec3 normal = Vec3::UnitZ();  // unit, pointing towards the particles it holds
  Vec3 velocity = Vec3::Zero(); // m/s
  bool finite = false;
  Vec3 axis_u = Vec3::UnitX();       // unit, in the plane; axis_v = normal x axis_u
  double half_u = 0.0, half_v = 0.0; // half sizes of the rectangle (m)
  double area = 0.0;                 // m2 over which the servo measures stress (rectangle: its own)
  double friction = 0.0;             // Coulomb coefficient of ball-wall contacts
  // Curved jaw: a concave circular cylinder of this radius (m) whose apex is `point`, with
  // `normal` its normal there; its axis runs along axis_u through point + jaw_radius * normal,
  // and it spans jaw_half_angle (rad) either side of the apex. 0: flat.
  double jaw_radius = 0.0;
  double jaw_half_angle = 0.0;
  // Multiplies the ball-wall contact stiffnesses: below 1, a soft bearing strip (the cushion
  // of a Brazilian test) that spreads the load over more of the rim.
  double stiffness_factor = 1.0;
  StressServo servo;

  // Results of the last step (sums over its contacts in a fixed order).
  Vec3 force = Vec3::Zero();      // total force the particles exert on the wall (N)
  double contact_stiffness = 0.0; // sum of the normal stiffnesses of its contacts (N/m)
  double contact_speed = 0.0;     // stiffness-weighted mean velocity of the touching particles
                                  // along the normal (m/s)
  int contacts = 0;

  bool curved() const { return jaw_radius > 0.0; }
  Vec3 axis_v() const { return normal.cross(axis_u); }
  // Signed distance of a point from the surface (positive on the particles' side).
  double distance(const Vec3& p) const;
  // The surface's unit normal at its point nearest p, towards the particles.
  Vec3 normal_at(const Vec3& p) const;
  // Whether the projection of p on the surface lies within the rectangle, or within the
  // jaw's arc (always for planes). The margin is a length on the surface.
  bool covers(const Vec3& p, double margin = 0.0) const;
  // Where a sphere centred at p meets the wall: the unit normal from the wall's nearest point
  // towards p, and the distance to it, signed along the normal (< 0 behind the surface). A
  // finite rectangle is a plate with edges: beside it the nearest point is on its rim, so a
  // sphere rounds the rim instead of meeting the face at once when it slides back over it
  // (which would start the contact at the full depth its centre had reached past the plane),
  // and a grain that got out behind it meets its back face, not the front face at a depth of
  // up to a diameter.
  struct Touch {
    Vec3 normal;
    double distance;
    bool reachable; // false: the surface cannot touch a sphere there (beside a jaw's arc)
  };
  Touch touch(const Vec3& p) const;
  // Normal stress the particles exert on the wall (Pa, compression positive).
  double normal_stress() const { return area > 0.0 ? -force.dot(normal) / area : 0.0; }

  static Wall plane(std::string name, const Vec3& point, const Vec3& normal);
  static Wall rectangle(std::string name, const Vec3& centre, const Vec3& normal,
                        const Vec3& axis_u, double half_u, double half_v);
  // A jaw with its apex at `apex` and its normal there, curved about an axis along `axis`
  // (perpendicular to the normal), unbounded along that axis.
  static Wall jaw(std::string name, const Vec3& apex, const Vec3& normal, const Vec3& axis,
                  double radius, double half_angle);
};

} // namespace rj
