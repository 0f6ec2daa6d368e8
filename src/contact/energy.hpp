#pragma once
// What one force-displacement update does to the mechanical energy, when the solver tracks it
// (J): the strain energy the contact holds after the update, the work that friction slip
// dissipated during it, and the strain energy a bond held when it broke.
//   linear spring:  E = F^2 / (2 k)            (normal, shear, twist and bending alike)
//   friction slip:  dE = |Fs| (|Fs*| - |Fs|) / ks   the sliding force times the slip length
// Slip is a length the contact's own law sets, not the balance's remainder, so an energy
// budget that closes checks the whole step: kinematics, integration, damping and walls.
namespace rj {

struct ContactEnergy {
  double strain = 0.0;   // held after the update
  double slip = 0.0;     // dissipated by friction during the update
  double breakage = 0.0; // held by bonds that broke during the update

  ContactEnergy& operator+=(const ContactEnergy& o) {
    strain += o.strain;
    slip += o.slip;
    breakage += o.breakage;
    return *this;
  }
};

// Strain energy of a linear spring of stiffness k carrying force f (f^2 the squared force).
inline double spring_energy(double f2, double k) {
  return k > 0.0 ? 0.5 * f2 / k : 0.0;
}

} // namespace rj
