#pragma once
// The joint's contact map: which triangles of its surface carry load, and the contact-area
// ratio (the share of the shared surface in contact) that Grasselli measured in the lab.
// The surface is the lower wall's (the lower block stays put, so its frame is the model's).
//
// Contact is read from the walls' aperture, not from the smooth joints one by one: each wall
// is the surface as it was at insertion, moved by the mean displacement of its block's grains
// around the triangle (a patch), and a triangle is in contact where the two walls over its
// centroid are closer than a tolerance (or interpenetrate, where an asperity has been crushed
// into its debris). A single smooth joint's overlap is no such measure: the contact's overlap
// is tens of nanometres, the order of the walls' scatter from grain to grain, so its sign
// splits a face in contact about in half, and a joint whose spheres have drawn apart reads
// none. The patch's mean against a tolerance of micrometres splits nothing (docs/joint.md).
#include <cstdint>
#include <vector>

#include "contact/vec.hpp"
#include "model/model.hpp"
#include "surface/coverage.hpp"

namespace rj {

struct JointSurface;

struct ContactMap {
  // Per triangle: 1 in contact, 0 out of contact, -1 outside the shared footprint.
  std::vector<int8_t> state;
  double area_in_contact = 0, area_shared = 0; // m2, true (not plan) areas
  double ratio() const { return area_shared > 0 ? area_in_contact / area_shared : 0.0; }
};

// One grain of a wall: where it is now and how far it has moved since the joint was inserted.
struct WallGrain {
  Vec3 position;     // m
  Vec3 displacement; // m
};

struct ContactMapping {
  double patch_radius = 0; // m, plan radius of the grains whose mean moves a wall
  double tolerance = 0;    // m, largest aperture (normal to the triangle) that is contact
};

// Triangles whose centroid lies in `shared` (plan) are in contact when the aperture of the two
// walls over the centroid, each the surface moved by the mean displacement of its grains within
// the patch, is below the tolerance; a triangle with no grain of one wall in its patch is out
// of contact. Throws std::invalid_argument when the patch radius is not positive or the
// tolerance is negative.
ContactMap contact_map(const JointSurface& surface, const std::vector<WallGrain>& lower,
                       const std::vector<WallGrain>& upper, const PlanRectangle& shared,
                       const ContactMapping& mapping);

// The map of a model's joint. The walls' grains are the particles within three largest radii of
// the surface at insertion on each side, not gouge; the patch is twice the largest radius, the
// tolerance a hundredth of the mean radius. Shared is the plan overlap of the two halves of the
// shear box when the model has one (walls "lower x-" ... "upper x+"), else the surface's
// bounds. Empty (ratio 0) without a joint.
ContactMap joint_contact_map(const Model& m);
ContactMapping default_contact_mapping(const Model& m);

} // namespace rj
