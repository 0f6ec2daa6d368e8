#pragma once
// The mechanical energy budget of a run (J), as PFC's energy tracking keeps it. The work done
// on the particles from outside (walls, prescribed motion, gravity, applied loads) goes into
// their motion and into the springs of contacts, bonds and joints, or is dissipated by friction
// slip, by bonds breaking (the strain energy they held) and by local damping:
//   W = dEk + dEs + Ef + Eb + Ed.
// Each term is measured on its own (W at the boundaries, Ek from the velocities, Es from the
// springs' forces, Ef from the slip lengths, Eb when a bond breaks, Ed from the damping forces
// and the velocities), so the remainder of the budget is the model's own energy error.
namespace rj {

struct EnergyLedger {
  bool on = false;      // tracked by the solver (every contact update adds its energies)
  bool started = false; // the first tracked step has set the reference
  // Since the first tracked step.
  double boundary_work = 0.0; // W
  double friction = 0.0;      // Ef
  double bond_breakage = 0.0; // Eb
  double damping = 0.0;       // Ed
  // At the last step, and at the first tracked one.
  double kinetic = 0.0, strain = 0.0;
  double kinetic_start = 0.0, strain_start = 0.0;

  // Energy stored and dissipated since the first tracked step.
  double absorbed() const {
    return (kinetic - kinetic_start) + (strain - strain_start) + friction + bond_breakage + damping;
  }
  // W minus what the model absorbed: zero for an exact integration.
  double imbalance() const { return boundary_work - absorbed(); }

  // Starts the budget again at the next step.
  void restart() { *this = EnergyLedger{.on = on}; }
};

} // namespace rj
