#include "procedure/compression.hpp"

#include <stdexcept>

#include "solve/neighbors.hpp"

namespace rj {

void start_platen_compression(Model& m, double strain_per_step) {
  std::vector<Wall> platens;
  for (const Wall& w : m.walls)
    if (w.name == "z-" || w.name == "z+") platens.push_back(w);
  if (platens.size() != 2 || platens[0].name != "z-")
    throw std::invalid_argument("platen compression needs the z- and z+ walls of a packed box");
  m.walls = platens;
  rebuild_neighbors(m, true);
  const double height = m.walls[1].point.z() - m.walls[0].point.z();
  const double speed = 0.5 * strain_per_step * height / m.dt;
  m.walls[0].velocity = Vec3(0, 0, speed);
  m.walls[1].velocity = Vec3(0, 0, -speed);
}

double platen_stress(const Model& m) {
  for (const Wall& w : m.walls)
    if (w.name == "z+") return w.normal_stress();
  return 0.0;
}

} // namespace rj
