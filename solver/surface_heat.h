#pragma once
// The thermal state of a rigid body's surface (issue 18: the tool's temperature beside Table
// 14.1). The chapter's tool is rigid and adiabatic: the friction heat of the rake face stays in
// the chip's spheres, and no rake-zone temperature can be reported. Here a body may carry
// patches of its surface, each over a one-dimensional conduction column into the body:
//
//   rho c dT/dt = d/dn (k dT/dn)    along the inward normal n, 0 < n < depth,
//   -k dT/dn = q(t) at the surface (the heat the contacts bring), dT/dn = 0 at n = depth.
//
// A column of cells whose thickness grows geometrically from `first_cell` (the steep gradient
// is at the surface), stepped by implicit Euler (unconditionally stable, so the particles' heat
// step sets the time step, not the tool's fine cells), solved per column by the Thomas
// algorithm. The column's energy is conserved to round-off: what the contacts deposit is in
// the cells. Conduction along the surface between patches is left out: over the few
// milliseconds of a DEM cut heat penetrates sqrt(k t / (rho c)) ~ 0.1-0.3 mm into carbide,
// about the patches' spacing along the face, so lateral flow is second order there (and the
// closed form for a half-space under a uniform flux, verification.md, is what it is tested on).
//
// Which patch: a contact point (in body coordinates) belongs to the nearest patch centre.
//
// Units: SI throughout; temperatures in K.
#include <cstddef>
#include <istream>
#include <optional>
#include <ostream>
#include <vector>

#include <Eigen/Core>

#include "solver/parameter_error.h"
#include "solver/result.h"

namespace demcal::solver {

struct SurfaceHeatMaterial {
  double conductivity = 50.0;    // [W/(m K)] > 0
  double density = 14500.0;      // [kg/m^3] > 0
  double specific_heat = 220.0;  // [J/(kg K)] > 0
};

// The flux surface A of eq. 7 between a touching sphere and the body (the chapter leaves it to
// its ref. [23]).
// - kSpot: the elastic contact's spot, as between touching spheres: G_sphere = lambda pi R delta /
//   (R - delta) (eq. 7's pair form against the sphere's mirror image across the face, halved),
//   with the body's constriction G_body = 2 a k_body, a = sqrt(R delta) (Holm), in series.
// - kFace: a full interface, as a bonded neighbour: the rods' cross-section pi R^2 over the
//   centre's distance R to the face, G_sphere = lambda pi R, with G_body = 2 R k_body. A chip
//   pressed on the rake face near the edge is in seizure (its real contact area is its
//   apparent area), which a sphere's Hertz spot, a few per cent of its share of the face at
//   the overlaps the tool makes, does not represent.
enum class SurfaceContact { kSpot, kFace };

struct SurfacePatch {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // body frame [m]
  double area = 0;                                   // [m^2] > 0
};

struct SurfaceColumnGrid {
  double depth = 1e-3;       // [m] >= first_cell: the column's length into the body
  double first_cell = 5e-6;  // [m] > 0: the surface cell's thickness
  double growth = 1.2;       // [1] >= 1: each cell this times thicker than the one above
};

class SurfaceHeat {
 public:
  SurfaceHeat() = default;
  // Refuses an empty patch list, a non-positive area or material value, or a grid outside
  // its ranges, naming the field.
  [[nodiscard]] static Result<SurfaceHeat, ParameterError> create(std::vector<SurfacePatch> patches,
                                                                  const SurfaceHeatMaterial& material,
                                                                  const SurfaceColumnGrid& grid,
                                                                  double initial_temperature,
                                                                  SurfaceContact contact = SurfaceContact::kSpot);

  [[nodiscard]] std::size_t patches() const noexcept { return patches_.size(); }
  [[nodiscard]] const SurfacePatch& patch(std::size_t k) const { return patches_[k]; }
  [[nodiscard]] std::size_t nearest_patch(const Eigen::Vector3d& body_point) const;
  // The surface cell's temperature [K] (at first_cell / 2 below the surface).
  [[nodiscard]] double surface_temperature(std::size_t k) const { return temperature_[k * cells_]; }
  // Heat capacity of the surface cell [J/K] (for the contacts' exchange).
  [[nodiscard]] double surface_heat_capacity(std::size_t k) const { return capacity_[k * cells_]; }
  // Heat [J] arriving at patch k's surface; it enters the cells at the next conduct().
  void deposit(std::size_t k, double joules) { pending_[k] += joules; }
  // One implicit Euler step of every column over h [s] with the pending deposits as the
  // surface's heat over the step.
  void conduct(double h);
  // Sum over the cells of rho c V (T - T_0) plus the pending deposits [J].
  [[nodiscard]] double stored_heat() const;
  [[nodiscard]] std::size_t cells_per_column() const noexcept { return cells_; }
  [[nodiscard]] double conductivity() const noexcept { return conductivity_; }  // the body's [W/(m K)]
  [[nodiscard]] SurfaceContact contact() const noexcept { return contact_; }
  // The conductance [W/K] between a sphere of radius r overlapping the face by delta and the
  // patch's surface (see SurfaceContact), lambda the spheres' eq. 7 conductivity.
  [[nodiscard]] double contact_conductance(double lambda, double r, double delta) const;
  // Depth of cell j's centre below the surface [m].
  [[nodiscard]] double cell_depth(std::size_t j) const { return centre_depth_[j]; }
  [[nodiscard]] double cell_temperature(std::size_t k, std::size_t j) const { return temperature_[k * cells_ + j]; }

  void save(std::ostream& out) const;
  [[nodiscard]] bool load(std::istream& in);

 private:
  std::vector<SurfacePatch> patches_;
  std::size_t cells_ = 0;
  double initial_temperature_ = 0;
  double conductivity_ = 0;
  SurfaceContact contact_ = SurfaceContact::kSpot;
  std::vector<double> centre_depth_;  // per cell of a column
  std::vector<double> thickness_;     // per cell of a column [m]
  std::vector<double> capacity_;      // per cell of every column [J/K], patch-major
  std::vector<double> conductance_;   // between cell j and j+1 of every column [W/K]
  std::vector<double> temperature_;   // per cell of every column [K]
  std::vector<double> pending_;       // per patch [J]
  std::vector<double> a_, b_, c_, d_;  // the Thomas solve's scratch (one column)
};

}  // namespace demcal::solver
