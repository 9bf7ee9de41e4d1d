#include "solver/hertz_contact.h"

namespace demcal::solver {

double hertz_restitution_for_damping(double alpha) {
  // u'' = -u^(3/2) - alpha u^(1/4) u' (force clamped at zero), u(0) = 0, u'(0) = 1: the
  // collision scaled by delta_0 with v t_0 = delta_0 and m delta_0 / t_0^2 = K delta_0^(3/2).
  // The undamped contact lasts about 3.2 time units; 20,000 RK4 steps resolve it to ~1e-10.
  auto accel = [alpha](double u, double du) {
    if (u <= 0) return 0.0;
    const double f = u * std::sqrt(u) + alpha * std::sqrt(std::sqrt(u)) * du;
    return f > 0 ? -f : 0.0;
  };
  const double h = 2e-4;
  double u = 0, du = 1;
  for (int step = 0; step < 200000; ++step) {
    const double k1u = du, k1v = accel(u, du);
    const double k2u = du + 0.5 * h * k1v, k2v = accel(u + 0.5 * h * k1u, du + 0.5 * h * k1v);
    const double k3u = du + 0.5 * h * k2v, k3v = accel(u + 0.5 * h * k2u, du + 0.5 * h * k2v);
    const double k4u = du + h * k3v, k4v = accel(u + h * k3u, du + h * k3v);
    const double nu = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    const double ndu = du + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (nu <= 0 && step > 0) {
      // Interpolate the velocity at the crossing u = 0 linearly in u.
      const double frac = u / (u - nu);
      return -(du + frac * (ndu - du));
    }
    u = nu, du = ndu;
  }
  return 0.0;  // never separates: fully damped
}

double hertz_damping_for_restitution(double restitution) {
  if (restitution >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (hertz_restitution_for_damping(hi) > restitution) hi *= 2.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution_for_damping(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

HertzLaw make_hertz_law(double contact_modulus, double poisson_ratio, double restitution, double friction) {
  const double plane = contact_modulus / (1.0 - poisson_ratio * poisson_ratio);
  return {0.5 * plane, plane, 2.0 * (1.0 - poisson_ratio) / (2.0 - poisson_ratio),
          hertz_damping_for_restitution(restitution), friction};
}

}  // namespace demcal::solver
