#include "model/particles.hpp"

#include <numbers>

namespace rj {
namespace {

template <class T> void apply_order(std::vector<T>& a, std::span<const uint32_t> order) {
  std::vector<T> out(a.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}

template <class T> void compact(std::vector<T>& a, const std::vector<bool>& keep) {
  size_t n = 0;
  for (size_t k = 0; k < a.size(); ++k)
    if (keep[k]) a[n++] = a[k];
  a.resize(n);
}

} // namespace

uint32_t Particles::add(const Vec3& position, double radius, double density) {
  const uint32_t k = static_cast<uint32_t>(x.size());
  x.push_back(position);
  v.push_back(Vec3::Zero());
  w.push_back(Vec3::Zero());
  f.push_back(Vec3::Zero());
  t.push_back(Vec3::Zero());
  x0.push_back(position);
  x_ref.push_back(position);
  r.push_back(radius);
  mass.push_back(0.0);
  inertia.push_back(0.0);
  id.push_back(id.empty() ? 0 : id.back() + 1);
  flags.push_back(0);
  side.push_back(0);
  joint_distance.push_back(0.0);
  set_density(k, density);
  return k;
}

void Particles::set_density(size_t k, double density) {
  const double volume = 4.0 / 3.0 * std::numbers::pi * r[k] * r[k] * r[k];
  mass[k] = density * volume;
  inertia[k] = 0.4 * mass[k] * r[k] * r[k];
}

void Particles::permute(std::span<const uint32_t> order) {
  apply_order(x, order);
  apply_order(v, order);
  apply_order(w, order);
  apply_order(f, order);
  apply_order(t, order);
  apply_order(x0, order);
  apply_order(x_ref, order);
  apply_order(r, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(id, order);
  apply_order(flags, order);
  apply_order(side, order);
  apply_order(joint_distance, order);
}

std::vector<uint32_t> Particles::remove_unless(const std::vector<bool>& keep) {
  std::vector<uint32_t> map(size(), UINT32_MAX);
  uint32_t n = 0;
  for (size_t k = 0; k < size(); ++k)
    if (keep[k]) map[k] = n++;
  compact(x, keep);
  compact(v, keep);
  compact(w, keep);
  compact(f, keep);
  compact(t, keep);
  compact(x0, keep);
  compact(x_ref, keep);
  compact(r, keep);
  compact(mass, keep);
  compact(inertia, keep);
  compact(id, keep);
  compact(flags, keep);
  compact(side, keep);
  compact(joint_distance, keep);
  return map;
}

} // namespace rj
