#pragma once
// The joint's contact map: which triangles of its surface carry load, and the contact-area
// ratio (the share of the shared surface in contact) that Grasselli measured in the lab.
// The surface is the lower wall's (the lower block stays put, so its frame is the model's).
// A triangle takes the state of the nearest smooth joint to its centroid in plan: in contact
// when that joint is bonded or its walls overlap. (At the particles' scale the walls'
// overlap scatters by far more than the contact's own overlap, so the ratio in the engine is
// noisy: docs/joint.md.) Triangles finer than the particles then still tile the
// contact, and a triangle with no joint within reach (where the walls have parted further
// than the particles' spacing) is out of contact.
#include <cstdint>
#include <vector>

#include "contact/vec.hpp"
#include "model/model.hpp"
#include "surface/coverage.hpp"
#include "surface/mesh.hpp"

namespace rj {

struct ContactMap {
  // Per triangle: 1 in contact, 0 out of contact, -1 outside the shared footprint.
  std::vector<int8_t> state;
  double area_in_contact = 0, area_shared = 0; // m2, true (not plan) areas
  double ratio() const { return area_shared > 0 ? area_in_contact / area_shared : 0.0; }
};

// Triangles whose centroid lies in `shared` (plan) take the state of the nearest of `points`
// (plan distance) within `reach`; `touching[k]` says whether point k is in contact. Throws
// std::invalid_argument when the sizes differ or reach is not positive.
ContactMap contact_map(const TriangleMesh& surface, const std::vector<Vec3>& points,
                       const std::vector<char>& touching, const PlanRectangle& shared,
                       double reach);

// The map of a model's joint: its smooth joints' contact points (halfway between their
// particles), in contact when bonded or its walls overlap; shared is the plan overlap of the two
// halves of the shear box when the model has one (walls "lower x-" ... "upper x+"), else the
// surface's bounds; reach twice the largest radius. Empty (ratio 0) without a joint.
ContactMap joint_contact_map(const Model& m);

} // namespace rj
