#pragma once
// Rigid bodies of the virtual tests: a triangle Mesh placed in the world by a pose, moved in
// one of three ways (issue 3, "Rigid bodies"; chapter sections 14.3.2.3, 14.3.2.5, 14.3.2.7):
//   kinematic   - prescribed velocity and angular velocity (cutting tool, fixed anvils);
//   translating - free translation of a mass, optionally along one axis only (Charpy striker);
//   pivoting    - one rotational degree of freedom about an axis through a pivot, held by a
//                 rotational spring-damper (the chapter's elastically supported tool), the
//                 pivot itself carried at a prescribed velocity (the tool's feed).
// The particles' loads on the body are summed into force/torque by MeshContacts; advance(dt)
// then moves the body with its own integrator and books the work of those loads.
//
// Co-simulation (section 14.3.2.7): a pivoting body exchanges loads and state with the
// particle solver every `coupling_steps` calls of advance(). In between, the loads are summed
// (their time average is what the multi-body side receives) and the pose the particles see
// is extrapolated with the angular rate of the last exchange; at the exchange, the separate
// integrator (RotationalOscillator, `substeps` Newmark steps) advances the angle over the
// whole coupling interval with that average torque held constant.
//
// Units: SI. Torques and angular quantities about the world axis given; angles in radians.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <iosfwd>
#include <optional>
#include <vector>

#include "solver/mesh.h"
#include "solver/parameter_error.h"

namespace demcal::solver {

enum class BodyMotion { kKinematic, kTranslating, kPivoting };

struct KinematicMotion {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // [m/s] of the body origin
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // [rad/s], about the body origin
};

struct TranslatingMotion {
  double mass = 1.0;                                           // [kg], > 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // [m/s] at t = 0
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();              // zero: free in 3D; else moves along it only
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();    // [N], e.g. m g; not counted as contact work
};

struct PivotMotion {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // [m], a world point on the axis at t = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // rotation axis (normalised on construction)
  double stiffness = 0.0;   // k_theta [N m/rad], >= 0; the spring is relaxed at angle 0
  double damping = 0.0;     // c_theta [N m s/rad], >= 0
  double inertia = 1.0;     // J [kg m^2] about the axis, > 0
  double angle = 0.0;       // [rad] at t = 0 (rotation of the mesh from its given pose)
  double angular_rate = 0.0;                                   // [rad/s] at t = 0
  Eigen::Vector3d carrier_velocity = Eigen::Vector3d::Zero();  // [m/s], prescribed motion of the pivot
  int coupling_steps = 1;   // exchange loads/state every N calls of advance(), >= 1
  int substeps = 1;         // Newmark steps per exchange interval, >= 1
};

// The separate multi-body integrator of one rotational degree of freedom,
// J theta'' + c theta' + k theta = T, by Newmark's average-acceleration rule (beta = 1/4,
// gamma = 1/2) with T constant over the step: unconditionally stable, so the coupling step may
// be far above the particle step; for c = 0 it keeps J w^2/2 + k theta^2/2 exactly (up to
// round-off) under T = 0, and its relative period error is (w h)^2/12.
struct RotationalOscillator {
  double stiffness = 0, damping = 0, inertia = 1;
  double angle = 0, rate = 0;      // [rad], [rad/s]
  double load_work = 0;            // integral of T dtheta [J]
  double damping_work = 0;         // integral of c w^2 dt [J], >= 0

  void step(double torque, double h);
  [[nodiscard]] double kinetic_energy() const { return 0.5 * inertia * rate * rate; }
  [[nodiscard]] double spring_energy() const { return 0.5 * stiffness * angle * angle; }
};

class RigidBody {
 public:
  // `position` [m] and `rotation` place the mesh's body frame in the world at t = 0.
  static RigidBody kinematic(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                             const KinematicMotion& motion);
  static RigidBody translating(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                               const TranslatingMotion& motion);
  static RigidBody pivoting(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                            const PivotMotion& motion);

  // Refuses a non-positive mass or inertia, negative stiffness/damping, a zero axis,
  // coupling_steps or substeps below 1, or a non-finite pose; names the field.
  [[nodiscard]] std::optional<ParameterError> validate() const;

  [[nodiscard]] BodyMotion motion() const noexcept { return kind_; }
  [[nodiscard]] const Mesh& mesh() const noexcept { return mesh_; }
  [[nodiscard]] const Eigen::Vector3d& position() const noexcept { return position_; }   // body origin [m]
  [[nodiscard]] const Eigen::Matrix3d& rotation() const noexcept { return rotation_; }   // body -> world
  [[nodiscard]] Eigen::Vector3d velocity() const;          // of the body origin [m/s]
  [[nodiscard]] Eigen::Vector3d angular_velocity() const;  // [rad/s]
  [[nodiscard]] Eigen::Vector3d velocity_at(const Eigen::Vector3d& world_point) const;
  [[nodiscard]] Eigen::Vector3d to_world(const Eigen::Vector3d& body_point) const {
    return position_ + rotation_ * body_point;
  }
  [[nodiscard]] double time() const noexcept { return time_; }

  // ---- loads of the current step (world frame; torque about position()) ----
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // [N m]
  void add_load(const Eigen::Vector3d& f, const Eigen::Vector3d& world_point) {
    force += f;
    torque += (world_point - position_).cross(f);
  }
  // The same loads split by where the contact point lies, into the normal part and the
  // tangential (friction) part [N, world frame]: inside a triangle (triangle_*_load, sized to
  // the mesh), or on an edge or a vertex of the mesh (edge_*_load, where the normal is not a
  // face's). A result that needs the load on one face of the body (the cutting tool's rake
  // face: how much of its friction the chip mobilises) sums that face's triangles.
  std::vector<Eigen::Vector3d> triangle_normal_load, triangle_friction_load;
  Eigen::Vector3d edge_normal_load = Eigen::Vector3d::Zero(), edge_friction_load = Eigen::Vector3d::Zero();
  // add_load(normal_part + friction_part, world_point), also booked on `triangle`, or on the
  // edges when triangle < 0.
  void add_contact_load(int triangle, const Eigen::Vector3d& normal_part, const Eigen::Vector3d& friction_part,
                        const Eigen::Vector3d& world_point) {
    add_load(normal_part + friction_part, world_point);
    if (triangle < 0) {
      edge_normal_load += normal_part, edge_friction_load += friction_part;
    } else {
      triangle_normal_load[static_cast<std::size_t>(triangle)] += normal_part;
      triangle_friction_load[static_cast<std::size_t>(triangle)] += friction_part;
    }
  }
  void clear_loads() noexcept {
    force.setZero(), torque.setZero(), edge_normal_load.setZero(), edge_friction_load.setZero();
    for (auto& l : triangle_normal_load) l.setZero();
    for (auto& l : triangle_friction_load) l.setZero();
  }

  // Moves the body over dt [s] under the loads now summed (call once per particle step,
  // after the contact forces, before clear_loads()).
  void advance(double dt);

  // ---- energy book [J] ----
  // Work of the particles' loads on the body: integral of F.v + T.w dt as the body's own
  // integrator sees it (translating: F . (v_old + v_new)/2 per kick, so that kinetic energy
  // changes by exactly this plus the external force's work; pivoting: the exchanged average
  // torque times the angle step plus F . carrier_velocity dt). The work the body does ON the
  // particles is minus this.
  [[nodiscard]] double load_work() const noexcept { return load_work_; }
  [[nodiscard]] double external_work() const noexcept { return external_work_; }  // translating only
  // Pivoting: the share of load_work() done against the pivot's prescribed carrier motion
  // (F . carrier_velocity dt); load_work() - carrier_work() = kinetic + spring + damping.
  [[nodiscard]] double carrier_work() const noexcept { return carrier_work_; }
  [[nodiscard]] double kinetic_energy() const;   // translating: m v^2/2; pivoting: J w^2/2; kinematic: 0
  [[nodiscard]] double spring_energy() const;    // pivoting: k theta^2/2
  [[nodiscard]] double damping_work() const;     // pivoting: integral of c w^2 dt

  // ---- pivoting state ----
  [[nodiscard]] double angle() const;          // [rad] as last exchanged
  [[nodiscard]] double angular_rate() const;   // [rad/s] as last exchanged
  [[nodiscard]] Eigen::Vector3d pivot() const; // [m], where the pivot is now
  [[nodiscard]] bool exchanged() const noexcept { return exchanged_; }  // the last advance() was an exchange

  // ---- checkpoints ----
  // Writes the whole body: mesh, pose, motion, the integrator's and the co-simulation's
  // state, the loads of the current step and the energy book, so that a body read back by
  // load() continues bit-identically (Simulation::save_checkpoint calls it per body).
  void save(std::ostream& out) const;
  // Reads what save() wrote into *body; false on a truncated or inconsistent stream.
  [[nodiscard]] static bool load(std::istream& in, RigidBody* body);

 private:
  void place();
  void size_triangle_loads();

  Mesh mesh_;
  BodyMotion kind_ = BodyMotion::kKinematic;
  Eigen::Vector3d position0_ = Eigen::Vector3d::Zero(), position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation0_ = Eigen::Matrix3d::Identity(), rotation_ = Eigen::Matrix3d::Identity();
  double time_ = 0;
  KinematicMotion kinematic_;
  TranslatingMotion translating_;
  PivotMotion pivot_;
  RotationalOscillator oscillator_;
  bool started_ = false;
  bool exchanged_ = false;
  int steps_since_exchange_ = 0;
  double time_at_exchange_ = 0;
  double torque_impulse_ = 0;  // integral of the axial torque about the pivot since the last exchange
  double load_work_ = 0, external_work_ = 0, carrier_work_ = 0;
};

}  // namespace demcal::solver
