// A procedure header, included from the solve layer (must not compile) and from the procedure
// layer (must): the layers are enforced by the include folders the build gives each layer.
#include "procedure/pack.hpp"

int main() {
  return rj::porosity_in_bounds(0.3) ? 0 : 1;
}
