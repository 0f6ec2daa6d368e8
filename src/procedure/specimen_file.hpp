#pragma once
// A specimen as rj-specimen makes it from a material file, and its state file with the
// nominal geometry it was made to (shape, size, rmin, ratio, seed), so that lab tests take
// their stresses over the nominal dimensions, as a lab does, and tools can copy its resolution.
#include <filesystem>
#include <optional>

#include "io/material_file.hpp"
#include "procedure/specimen.hpp"

namespace rj {

// The genesis settings of a specimen of this material: porosity, locked-in stress and bond
// gap from the material file, the rest as given (rj-specimen's path; rj-calibrate builds its
// trial specimens with it too).
SpecimenSpec specimen_spec_for(const MaterialFile& material, SpecimenShape shape, const Vec3& size,
                               double rmin, double ratio, uint64_t seed);

// save_model plus the field array "specimen_nominal": shape (1 box, 2 cylinder, 3 disc), the
// size (m, x y z as SpecimenSpec::size), rmin (m), ratio and seed. Atomic.
void save_specimen(const std::filesystem::path& path, const Model& m, const SpecimenSpec& spec);

// load_model; *nominal gets the spec recorded by save_specimen (shape, size, rmin, ratio,
// seed; the genesis settings left at their defaults), or nothing for a state without it.
Model load_specimen(const std::filesystem::path& path, std::optional<SpecimenSpec>* nominal);

// rmin and ratio of a specimen file: recorded ones, else from the radii (smallest, and
// largest over smallest).
struct Resolution {
  double rmin = 0.0, ratio = 0.0;
  bool recorded = false;
};
Resolution specimen_resolution(const std::filesystem::path& path);

} // namespace rj
