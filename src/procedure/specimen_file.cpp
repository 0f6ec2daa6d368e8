#include "procedure/specimen_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "state/model_state.hpp"

namespace rj {

namespace {

const char* const field_name = "specimen_nominal";

double shape_code(SpecimenShape s) {
  switch (s) {
  case SpecimenShape::box:
    return 1.0;
  case SpecimenShape::cylinder:
    return 2.0;
  case SpecimenShape::disc:
    return 3.0;
  }
  return 0.0;
}

std::optional<SpecimenSpec> nominal_of(const vtk::PolyData& d, const std::string& what) {
  const vtk::DataArray* a = d.find_field_array(field_name);
  if (!a) return std::nullopt;
  const std::vector<double>& v = a->as<double>();
  if (v.size() != 7)
    throw std::runtime_error(what + ": field '" + field_name + "' has " + std::to_string(v.size()) +
                             " values, not 7");
  SpecimenSpec s;
  if (v[0] == 1.0)
    s.shape = SpecimenShape::box;
  else if (v[0] == 2.0)
    s.shape = SpecimenShape::cylinder;
  else if (v[0] == 3.0)
    s.shape = SpecimenShape::disc;
  else
    throw std::runtime_error(what + ": field '" + field_name + "' has an unknown shape code");
  s.size = Vec3(v[1], v[2], v[3]);
  s.rmin = v[4];
  s.ratio = v[5];
  if (!(s.size.minCoeff() > 0.0) || !(s.rmin > 0.0) || !(s.ratio >= 1.0) || !(v[6] >= 0.0))
    throw std::runtime_error(what + ": field '" + field_name +
                             "' has a size, rmin, ratio or seed out of range");
  s.seed = static_cast<uint64_t>(v[6]);
  return s;
}

} // namespace

SpecimenSpec specimen_spec_for(const MaterialFile& material, SpecimenShape shape, const Vec3& size,
                               double rmin, double ratio, uint64_t seed) {
  SpecimenSpec s;
  s.shape = shape;
  s.size = size;
  s.rmin = rmin;
  s.ratio = ratio;
  s.seed = seed;
  s.porosity = material.porosity;
  s.isotropic_stress = material.isotropic_stress;
  s.bond_gap = material.bond_gap_ratio;
  return s;
}

void save_specimen(const std::filesystem::path& path, const Model& m, const SpecimenSpec& spec) {
  vtk::PolyData d = model_to_polydata(m);
  vtk::DataArray a;
  a.name = field_name;
  a.values = std::vector<double>{shape_code(spec.shape),
                                 spec.size.x(),
                                 spec.size.y(),
                                 spec.size.z(),
                                 spec.rmin,
                                 spec.ratio,
                                 static_cast<double>(spec.seed)};
  d.field_data.push_back(std::move(a));
  vtk::write_vtp(path, d);
}

Model load_specimen(const std::filesystem::path& path, std::optional<SpecimenSpec>* nominal) {
  const vtk::PolyData d = vtk::read_vtp(path);
  Model m = model_from_polydata(d, path.string());
  if (nominal) *nominal = nominal_of(d, path.string());
  return m;
}

Resolution specimen_resolution(const std::filesystem::path& path) {
  std::optional<SpecimenSpec> nominal;
  const Model m = load_specimen(path, &nominal);
  Resolution r;
  if (nominal) {
    r.rmin = nominal->rmin, r.ratio = nominal->ratio, r.recorded = true;
    return r;
  }
  if (m.particles.size() == 0) throw std::runtime_error(path.string() + ": no particles");
  const auto [lo, hi] = std::minmax_element(m.particles.r.begin(), m.particles.r.end());
  r.rmin = *lo;
  r.ratio = *hi / *lo;
  return r;
}

} // namespace rj
