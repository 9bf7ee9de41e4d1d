#pragma once
// Contact between the spheres and the triangle meshes of the rigid bodies (issue 3,
// "Contact"; chapter section 14.3.2.5: the tool's triangles interact with the spheres by the
// Hertz law). The same physics as the particle-particle law, with the mesh rigid:
//
//   normal   F_n = K delta^(3/2) + D delta^(1/4) d(delta)/dt, clamped at >= 0 (never pulls),
//            K = (4/3) E* sqrt(R), E* = contact_modulus / (1 - poisson_ratio^2) (a rigid wall:
//            the wall's compliance term of 1/E* vanishes), R* = R, m* = m of the particle
//            (the body is taken as infinitely heavier);
//            D = alpha sqrt(m* K), alpha(e) solved once per restitution from the
//            dimensionless collision u'' = -u^(3/2) - alpha u^(1/4) u', so the rebound
//            coefficient is `restitution` at every impact speed;
//   tangent  spring k_t = 2 (1 - nu)/(2 - nu) * 2 E* sqrt(R delta) (Mindlin, no-slip) on the
//            accumulated tangential displacement, capped by Coulomb |F_t| <= mu F_n; the slip
//            dissipates mu F_n |slip|. No tangential dashpot.
//   rolling  a torque against the sphere's spin relative to the body, of size mu_r R F_n
//            (rolling resistance of the constant-torque kind: Ai et al. 2011's model A),
//            capped at the torque that would stop that relative spin within the step, so
//            that it damps the spin to rest and never reverses it. Its work is dissipated
//            and counted with the slip. mu_r = 0 (the default) leaves the spin free: the
//            chapter's central rods carry no torque, so then a sphere that the body's
//            friction drags rolls instead of sliding (docs/validation.md, cutting).
//
// Which contact: one per (particle, body), at the point of the whole mesh nearest to the
// centre (closest point on each candidate triangle, Ericson's regions, then the smallest
// signed distance). For the convex meshes the builders make, that point is unique, so a
// sphere on a shared edge or vertex, or on the diagonal of a flat face, gets one Hertz
// force along the edge/vertex (or face) normal and not two. The signed distance is measured
// along the face normal for a face point and |c - q| for an edge or vertex point on the
// outer side; a centre may sit behind a face by up to its radius (overlap up to 2R). The
// tangential history is keyed by (particle, body), so it survives the contact moving from
// one triangle to the next.
//
// Broad phase: per body, the world bounding box of its mesh against each particle (a
// vectorisable scan of x, y, z), then the mesh's triangle grid in body coordinates. Buffers
// are kept between calls: a warmed-up step does not allocate.
//
// Units: SI throughout.
#include <cstdint>
#include <optional>
#include <vector>

#include "solver/parameter_error.h"
#include "solver/particles.h"
#include "solver/rigid_body.h"

namespace demcal::solver {

struct MeshContactLaw {
  double contact_modulus = 7e10;  // [Pa], the particles' Young's modulus E
  double poisson_ratio = 0.3;     // [1], of the particles, in (-1, 0.5)
  double restitution = 1.0;       // [1], in (0, 1]
  double friction = 0.0;          // [1], Coulomb mu >= 0
  double friction_heat_fraction = 0.0;  // [1] in [0, 1]: share of slip work added to the particle's heat_rate
  double rolling_friction = 0.0;  // [1], mu_r >= 0: rolling torque mu_r R F_n against the relative spin
};

// Refuses a law outside the ranges above, naming the field.
[[nodiscard]] std::optional<ParameterError> validate(const MeshContactLaw& law);

// alpha of the dashpot for restitution e in (0, 1] (e = 1 gives 0): depends on e only.
[[nodiscard]] double mesh_damping_for_restitution(double restitution);

struct MeshContactStepEnergy {
  double friction_work = 0;   // [J] dissipated by Coulomb slip and rolling resistance this step
  double damping_work = 0;    // [J] dissipated by the normal dashpot this step
  double elastic_energy = 0;  // [J] stored in the mesh contacts now (normal + tangential springs)
  std::size_t contacts = 0;   // active (particle, body) contacts
};

// The tangential history of one (particle, body) contact: the spring's stretch [m] in world
// coordinates. Public so a checkpoint can save and restore it.
struct MeshContactState {
  std::uint32_t body = 0;
  std::uint32_t particle = 0;
  double sx = 0, sy = 0, sz = 0;
};

// Where a contact touched the body after the last accumulate(): the overlap [m] and the
// contact point in body coordinates [m] (the body's thermal surface reads them, surface_heat.h).
struct MeshContactSpot {
  std::uint32_t body = 0;
  std::uint32_t particle = 0;
  double overlap = 0;
  double bx = 0, by = 0, bz = 0;
};

// The particles a mesh pass tests against each body, found beforehand by the threads over
// their own rows (so that the pass does not read every particle's position on one thread,
// pulling the other threads' freshly drifted rows into its core at every step):
// lists[t * bodies + b] are thread t's particles in body b's reach, ascending, and the threads'
// rows follow one another, so the lists of t = 0, 1, ... are the particles in ascending order.
struct MeshCandidateLists {
  const std::vector<std::uint32_t>* lists = nullptr;
  std::size_t threads = 0;
};

class MeshContacts {
 public:
  // Adds the contact forces and torques to p.f/p.t (and friction heat to p.heat_rate), and
  // the reactions to each body's force/torque (about its position()); does not clear either.
  // dt [s] is the step over which the tangential displacement accumulates. The law must have
  // passed validate(); it is not checked here. With candidates, only the listed particles are
  // tested (each list must hold every particle of its thread's rows inside reach()); without,
  // every particle.
  MeshContactStepEnergy accumulate(Particles& p, std::vector<RigidBody>& bodies, const MeshContactLaw& law, double dt,
                                   const MeshCandidateLists* candidates = nullptr);

  // Whether a sphere centred at (x, y, z) can touch the body: inside the world bounding box of
  // its mesh grown by the largest radius of p (the test accumulate() starts with).
  struct Reach {
    double lo[3], hi[3];
    [[nodiscard]] bool contains(double x, double y, double z) const noexcept {
      return !(x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1] || z < lo[2] || z > hi[2]);
    }
  };
  [[nodiscard]] Reach reach(const Particles& p, const RigidBody& body);
  // The largest particle radius, as the last reach() found it [m].
  [[nodiscard]] double largest_radius() const noexcept { return r_max_; }

  // The particles that touched a body in the last accumulate(), ascending, each once.
  [[nodiscard]] const std::vector<std::uint32_t>& touched() const noexcept { return touched_; }

  // Contacts alive after the last accumulate(), sorted by (body, particle).
  [[nodiscard]] const std::vector<MeshContactState>& history() const noexcept { return current_; }
  void restore_history(std::vector<MeshContactState> states) { current_ = std::move(states); }
  // The same contacts' spots, in the same order, when record_spots(true) asked for them (only
  // a body's thermal surface reads them: recording costs 3 % of the quick cutting slice's
  // speed); not in a checkpoint (the next step's accumulate() makes them again before the
  // heat pass reads them).
  [[nodiscard]] const std::vector<MeshContactSpot>& spots() const noexcept { return spots_; }
  void record_spots(bool on) noexcept { record_spots_ = on; }

 private:
  double alpha_ = 0.0;
  double alpha_restitution_ = -1.0;  // the restitution alpha_ was solved for
  std::vector<MeshContactState> current_, previous_;
  std::vector<MeshContactSpot> spots_;
  bool record_spots_ = false;
  std::vector<int> candidates_;
  std::vector<std::uint32_t> touched_;
  // The largest radius, of the particles when there were r_max_count_ of them (radii are
  // fixed once a run is set up).
  double r_max_ = 0;
  std::size_t r_max_count_ = SIZE_MAX;
};

}  // namespace demcal::solver
