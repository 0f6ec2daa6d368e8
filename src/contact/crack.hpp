#pragma once
// A broken bond: where and how the rock cracked.
#include <cstdint>

#include "contact/vec.hpp"

namespace rj {

enum class CrackMode : uint8_t { none = 0, tension = 1, shear = 2 };

struct Crack {
  Vec3 position;     // the bond's contact point when it broke (m)
  Vec3 normal;       // the bond's normal (unit)
  double time = 0.0; // s
  double size = 0.0; // bond radius: the crack's disc radius (m)
  int64_t step = 0;
  uint32_t id_i = 0, id_j = 0; // particle ids
  CrackMode mode = CrackMode::none;
  bool on_joint = false;
};

} // namespace rj
