#include "solver/particles.h"

#include <algorithm>
#include <numbers>

namespace demcal::solver {

std::size_t Particles::add(double px, double py, double pz, double r, double density, double specific_heat,
                           double initial_temperature) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  x.push_back(px), y.push_back(py), z.push_back(pz);
  vx.push_back(0), vy.push_back(0), vz.push_back(0);
  wx.push_back(0), wy.push_back(0), wz.push_back(0);
  fx.push_back(0), fy.push_back(0), fz.push_back(0);
  tx.push_back(0), ty.push_back(0), tz.push_back(0);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(m > 0 ? 1.0 / m : 0.0);
  inertia.push_back(0.4 * m * r * r);
  heat_capacity.push_back(m * specific_heat);
  temperature.push_back(initial_temperature);
  heat_rate.push_back(0);
  x0.push_back(px), y0.push_back(py), z0.push_back(pz);
  flags.push_back(kParticleFree);
  return x.size() - 1;
}

void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass,
                  &inv_mass, &inertia, &heat_capacity, &temperature, &heat_rate, &x0, &y0, &z0}) {
    v->reserve(n);
  }
  flags.reserve(n);
}

void Particles::clear_forces() noexcept {
  std::fill(fx.begin(), fx.end(), 0.0), std::fill(fy.begin(), fy.end(), 0.0), std::fill(fz.begin(), fz.end(), 0.0);
  std::fill(tx.begin(), tx.end(), 0.0), std::fill(ty.begin(), ty.end(), 0.0), std::fill(tz.begin(), tz.end(), 0.0);
  std::fill(heat_rate.begin(), heat_rate.end(), 0.0);
}

}  // namespace demcal::solver
