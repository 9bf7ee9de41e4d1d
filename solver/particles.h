#pragma once
// The particles of a run as a structure of arrays (one contiguous std::vector per field), so
// that the loops over particles vectorise and a rod or contact loop touches only the fields
// it needs. Spheres: isotropic inertia I = 2/5 m r^2, so Euler's equation (chapter eq. 2)
// reduces to I w' = t (the gyroscopic term w x I w vanishes for a sphere).
//
// Units: SI. Index i is the particle's identity for the whole run (particles are never
// re-ordered or removed while a run goes on; carving happens before the run starts).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace demcal::solver {

// Bit flags per particle.
enum ParticleFlag : std::uint8_t {
  kParticleFree = 0,
  kParticleFixed = 1u << 0,        // position held: velocity and acceleration stay zero
  kParticlePrescribed = 1u << 1,   // velocity prescribed by the caller (a clamp that moves)
};

struct Particles {
  // kinematics [m], [m/s], [rad/s]
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> wx, wy, wz;
  // force [N] and torque [N m] accumulated in the current step
  std::vector<double> fx, fy, fz;
  std::vector<double> tx, ty, tz;
  // properties
  std::vector<double> radius;          // [m]
  std::vector<double> mass;            // [kg]
  std::vector<double> inv_mass;        // [1/kg], 0 for fixed particles
  std::vector<double> inertia;         // [kg m^2], 2/5 m r^2
  std::vector<double> heat_capacity;   // [J/K] of the whole particle: m_i c_i of eq. (6)
  // heat
  std::vector<double> temperature;     // [K]
  std::vector<double> heat_rate;       // [W] accumulated in the current step
  // initial position [m], for displacement output and for restoring fixed particles
  std::vector<double> x0, y0, z0;
  std::vector<std::uint8_t> flags;

  [[nodiscard]] std::size_t size() const noexcept { return x.size(); }

  // Appends a sphere at rest; mass and inertia from density [kg/m^3] and radius [m],
  // heat capacity from the specific heat capacity [J/(kg K)].
  std::size_t add(double px, double py, double pz, double r, double density, double specific_heat,
                  double initial_temperature);

  void reserve(std::size_t n);
  void clear_forces() noexcept;  // zeroes f, t and heat_rate
};

}  // namespace demcal::solver
