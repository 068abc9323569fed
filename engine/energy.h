// The energy ledger: where the energy of a run went (J).
//
// Stored terms (kinetic, contact strain, gravitational potential) are computed from the state
// on demand; flow terms are accumulated step by step when WorldOptions::track_energy is on.
// Balance: kinetic + strain + potential + dissipated - boundary_work stays constant.
#pragma once

namespace interlock {

struct EnergyLedger {
  // Accumulated flows, J.
  double wall_work = 0.0;             // work done on the bodies by moving walls
  double applied_work = 0.0;          // work of user-applied body forces
  double friction_dissipated = 0.0;   // Coulomb slip
  double dashpot_dissipated = 0.0;    // viscous dashpots
  double damping_dissipated = 0.0;    // local non-viscous damping
  double bond_break_released = 0.0;   // elastic energy a parallel bond held when it broke
  double bond_plastic_dissipated = 0.0;  // plastic bending of parallel bonds past their yield
};

struct EnergyReport {
  double kinetic_translational = 0.0;
  double kinetic_rotational = 0.0;
  double strain = 0.0;      // elastic energy in contact springs
  double bond_strain = 0.0;  // elastic energy in intact parallel bonds
  double potential = 0.0;   // gravitational, relative to the origin
  EnergyLedger flows;

  double Kinetic() const { return kinetic_translational + kinetic_rotational; }
  double Dissipated() const {
    return flows.friction_dissipated + flows.dashpot_dissipated + flows.damping_dissipated +
           flows.bond_break_released + flows.bond_plastic_dissipated;
  }
  // Constant for an exact integrator; its drift measures the integration error.
  double Total() const {
    return Kinetic() + strain + bond_strain + potential + Dissipated() - flows.wall_work - flows.applied_work;
  }
};

}  // namespace interlock
