#include "solver/rigid_body.h"

#include <cmath>
#include <istream>
#include <ostream>
#include <string>
#include <utility>

#include "solver/checkpoint_io.h"

namespace demcal::solver {
namespace {

// Eigen's fixed-size types are written coefficient by coefficient (column-major, as stored),
// never as raw objects: their trivially-copyable status is not part of Eigen's contract.
template <class Derived>
void put_eigen(std::ostream& out, const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index k = 0; k < m.size(); ++k) checkpoint::put(out, m.derived().data()[k]);
}
template <class Derived>
bool get_eigen(std::istream& in, Eigen::MatrixBase<Derived>& m) {
  bool ok = true;
  for (Eigen::Index k = 0; k < m.size(); ++k) ok = ok && checkpoint::get(in, m.derived().data()[k]);
  return ok;
}

}  // namespace

void RotationalOscillator::step(double torque, double h) {
  // Average acceleration: theta1 = theta0 + h (w0 + w1)/2 and
  // J (w1 - w0) = h/2 [2 T - k (theta0 + theta1) - c (w0 + w1)]; with s = w0 + w1 this is
  // linear in s. The discrete energy balance is then exact:
  // delta(J w^2/2 + k theta^2/2) = (T - c s/2) * delta(theta), delta(theta) = h s/2.
  const double s = (2 * inertia * rate + h * torque - h * stiffness * angle) /
                   (inertia + 0.25 * h * h * stiffness + 0.5 * h * damping);
  const double dtheta = 0.5 * h * s;
  angle += dtheta;
  rate = s - rate;
  load_work += torque * dtheta;
  damping_work += damping * (0.5 * s) * dtheta;
}

RigidBody RigidBody::kinematic(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                               const KinematicMotion& motion) {
  RigidBody b;
  b.mesh_ = std::move(mesh);
  b.size_triangle_loads();
  b.kind_ = BodyMotion::kKinematic;
  b.position0_ = b.position_ = position;
  b.rotation0_ = b.rotation_ = rotation;
  b.kinematic_ = motion;
  return b;
}

RigidBody RigidBody::translating(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                                 const TranslatingMotion& motion) {
  RigidBody b;
  b.mesh_ = std::move(mesh);
  b.size_triangle_loads();
  b.kind_ = BodyMotion::kTranslating;
  b.position0_ = b.position_ = position;
  b.rotation0_ = b.rotation_ = rotation;
  b.translating_ = motion;
  if (b.translating_.axis.squaredNorm() > 0) {
    b.translating_.axis.normalize();
    b.translating_.velocity = b.translating_.axis * b.translating_.axis.dot(b.translating_.velocity);
  }
  return b;
}

RigidBody RigidBody::pivoting(Mesh mesh, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                              const PivotMotion& motion) {
  RigidBody b;
  b.mesh_ = std::move(mesh);
  b.size_triangle_loads();
  b.kind_ = BodyMotion::kPivoting;
  b.position0_ = position;
  b.rotation0_ = rotation;
  b.pivot_ = motion;
  if (b.pivot_.axis.squaredNorm() > 0) b.pivot_.axis.normalize();
  b.oscillator_ = {motion.stiffness, motion.damping, motion.inertia, motion.angle, motion.angular_rate, 0, 0};
  b.place();
  return b;
}

void RigidBody::size_triangle_loads() {
  triangle_normal_load.assign(mesh_.size(), Eigen::Vector3d::Zero());
  triangle_friction_load.assign(mesh_.size(), Eigen::Vector3d::Zero());
}

std::optional<ParameterError> RigidBody::validate() const {
  if (!position0_.allFinite() || !rotation0_.allFinite()) {
    return ParameterError{{"position", "rotation"}, "the body's pose must be finite"};
  }
  if (!(std::abs(rotation0_.determinant() - 1.0) < 1e-9) ||
      !((rotation0_.transpose() * rotation0_ - Eigen::Matrix3d::Identity()).norm() < 1e-9)) {
    return ParameterError{{"rotation"}, "rotation must be orthonormal with determinant +1"};
  }
  if (mesh_.size() == 0) return ParameterError{{"mesh"}, "a rigid body needs at least one triangle"};
  switch (kind_) {
    case BodyMotion::kKinematic:
      if (!kinematic_.velocity.allFinite() || !kinematic_.angular_velocity.allFinite()) {
        return ParameterError{{"velocity", "angular_velocity"}, "prescribed velocities must be finite"};
      }
      break;
    case BodyMotion::kTranslating:
      if (!(translating_.mass > 0) || !std::isfinite(translating_.mass)) {
        return ParameterError{{"mass"}, "mass = " + std::to_string(translating_.mass) + " kg must be > 0"};
      }
      if (!translating_.velocity.allFinite() || !translating_.external_force.allFinite() ||
          !translating_.axis.allFinite()) {
        return ParameterError{{"velocity", "axis", "external_force"}, "must be finite"};
      }
      break;
    case BodyMotion::kPivoting:
      if (!(pivot_.inertia > 0) || !std::isfinite(pivot_.inertia)) {
        return ParameterError{{"inertia"}, "inertia = " + std::to_string(pivot_.inertia) + " kg m^2 must be > 0"};
      }
      if (!(pivot_.stiffness >= 0)) {
        return ParameterError{{"stiffness"}, "stiffness = " + std::to_string(pivot_.stiffness) + " N m/rad must be >= 0"};
      }
      if (!(pivot_.damping >= 0)) {
        return ParameterError{{"damping"}, "damping = " + std::to_string(pivot_.damping) + " N m s/rad must be >= 0"};
      }
      if (!(pivot_.axis.squaredNorm() > 0) || !pivot_.axis.allFinite()) {
        return ParameterError{{"axis"}, "the pivot axis must be a finite non-zero vector"};
      }
      if (pivot_.coupling_steps < 1) {
        return ParameterError{{"coupling_steps"},
                              "coupling_steps = " + std::to_string(pivot_.coupling_steps) + " must be >= 1"};
      }
      if (pivot_.substeps < 1) {
        return ParameterError{{"substeps"}, "substeps = " + std::to_string(pivot_.substeps) + " must be >= 1"};
      }
      break;
  }
  return std::nullopt;
}

Eigen::Vector3d RigidBody::pivot() const { return pivot_.pivot + pivot_.carrier_velocity * time_; }

double RigidBody::angle() const { return kind_ == BodyMotion::kPivoting ? oscillator_.angle : 0.0; }
double RigidBody::angular_rate() const { return kind_ == BodyMotion::kPivoting ? oscillator_.rate : 0.0; }

void RigidBody::place() {
  // Pivoting: the pose the particles see is extrapolated from the last exchange with its rate.
  const double shown = oscillator_.angle + oscillator_.rate * (time_ - time_at_exchange_);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(shown, pivot_.axis).toRotationMatrix();
  rotation_ = turn * rotation0_;
  position_ = pivot() + turn * (position0_ - pivot_.pivot);
}

Eigen::Vector3d RigidBody::velocity() const { return velocity_at(position_); }

Eigen::Vector3d RigidBody::angular_velocity() const {
  switch (kind_) {
    case BodyMotion::kKinematic: return kinematic_.angular_velocity;
    case BodyMotion::kTranslating: return Eigen::Vector3d::Zero();
    case BodyMotion::kPivoting: return pivot_.axis * oscillator_.rate;
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d RigidBody::velocity_at(const Eigen::Vector3d& p) const {
  switch (kind_) {
    case BodyMotion::kKinematic: return kinematic_.velocity + kinematic_.angular_velocity.cross(p - position_);
    case BodyMotion::kTranslating: return translating_.velocity;
    case BodyMotion::kPivoting: return pivot_.carrier_velocity + (pivot_.axis * oscillator_.rate).cross(p - pivot());
  }
  return Eigen::Vector3d::Zero();
}

void RigidBody::advance(double dt) {
  exchanged_ = false;
  switch (kind_) {
    case BodyMotion::kKinematic: {
      // Work of the loads held over the step against the prescribed motion.
      load_work_ += (force.dot(kinematic_.velocity) + torque.dot(kinematic_.angular_velocity)) * dt;
      time_ += dt;
      // Pose from t directly (not summed step by step), so it is exactly the prescribed one.
      position_ = position0_ + kinematic_.velocity * time_;
      const double w = kinematic_.angular_velocity.norm();
      rotation_ = w > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(w * time_, kinematic_.angular_velocity / w) * rotation0_)
                        : rotation0_;
      break;
    }
    case BodyMotion::kTranslating: {
      // Leapfrog, matching the particles' velocity Verlet: loads at t_n kick the velocity from
      // t_{n-1/2} to t_{n+1/2} (the first kick half a step, from the given v(0)), then the
      // body drifts. Kinetic energy is kept at the half steps, where the kick's work is exact.
      TranslatingMotion& m = translating_;
      const double kick = started_ ? dt : 0.5 * dt;
      started_ = true;
      Eigen::Vector3d dv_load = force * (kick / m.mass), dv_ext = m.external_force * (kick / m.mass);
      if (m.axis.squaredNorm() > 0) {
        dv_load = m.axis * m.axis.dot(dv_load);
        dv_ext = m.axis * m.axis.dot(dv_ext);
      }
      const Eigen::Vector3d v_old = m.velocity;
      m.velocity += dv_load + dv_ext;
      const Eigen::Vector3d v_mean = 0.5 * (v_old + m.velocity);
      load_work_ += force.dot(v_mean) * kick;
      external_work_ += m.external_force.dot(v_mean) * kick;
      position_ += m.velocity * dt;
      time_ += dt;
      break;
    }
    case BodyMotion::kPivoting: {
      const Eigen::Vector3d about_pivot = torque + (position_ - pivot()).cross(force);
      torque_impulse_ += pivot_.axis.dot(about_pivot) * dt;
      carrier_work_ += force.dot(pivot_.carrier_velocity) * dt;  // the carrier's share (prescribed)
      load_work_ += force.dot(pivot_.carrier_velocity) * dt;
      time_ += dt;
      if (++steps_since_exchange_ >= pivot_.coupling_steps) {
        const double interval = time_ - time_at_exchange_;
        const double mean_torque = torque_impulse_ / interval;
        const double before = oscillator_.load_work;
        const double h = interval / pivot_.substeps;
        for (int k = 0; k < pivot_.substeps; ++k) oscillator_.step(mean_torque, h);
        load_work_ += oscillator_.load_work - before;
        time_at_exchange_ = time_;
        torque_impulse_ = 0;
        steps_since_exchange_ = 0;
        exchanged_ = true;
      }
      place();
      break;
    }
  }
}

double RigidBody::kinetic_energy() const {
  switch (kind_) {
    case BodyMotion::kKinematic: return 0.0;
    case BodyMotion::kTranslating: return 0.5 * translating_.mass * translating_.velocity.squaredNorm();
    case BodyMotion::kPivoting: return oscillator_.kinetic_energy();
  }
  return 0.0;
}

double RigidBody::spring_energy() const { return kind_ == BodyMotion::kPivoting ? oscillator_.spring_energy() : 0.0; }
double RigidBody::damping_work() const { return kind_ == BodyMotion::kPivoting ? oscillator_.damping_work : 0.0; }

}  // namespace demcal::solver

namespace demcal::solver {

void RigidBody::save(std::ostream& out) const {
  using checkpoint::put;
  put(out, static_cast<std::uint8_t>(kind_));
  put<std::uint64_t>(out, mesh_.vertices.size());
  for (const Eigen::Vector3d& v : mesh_.vertices) put_eigen(out, v);
  put(out, mesh_.triangles);
  put_eigen(out, position0_), put_eigen(out, position_), put_eigen(out, rotation0_), put_eigen(out, rotation_);
  put(out, time_);
  put_eigen(out, kinematic_.velocity), put_eigen(out, kinematic_.angular_velocity);
  put(out, translating_.mass), put_eigen(out, translating_.velocity), put_eigen(out, translating_.axis);
  put_eigen(out, translating_.external_force);
  put_eigen(out, pivot_.pivot), put_eigen(out, pivot_.axis);
  for (double d : {pivot_.stiffness, pivot_.damping, pivot_.inertia, pivot_.angle, pivot_.angular_rate}) put(out, d);
  put_eigen(out, pivot_.carrier_velocity), put(out, pivot_.coupling_steps), put(out, pivot_.substeps);
  for (double d : {oscillator_.stiffness, oscillator_.damping, oscillator_.inertia, oscillator_.angle, oscillator_.rate,
                   oscillator_.load_work, oscillator_.damping_work}) {
    put(out, d);
  }
  put(out, static_cast<std::uint8_t>(started_)), put(out, static_cast<std::uint8_t>(exchanged_));
  put(out, steps_since_exchange_);
  for (double d : {time_at_exchange_, torque_impulse_, load_work_, external_work_, carrier_work_}) put(out, d);
  put_eigen(out, force), put_eigen(out, torque);
}

bool RigidBody::load(std::istream& in, RigidBody* body) {
  using checkpoint::get;
  RigidBody b;
  std::uint8_t kind = 0;
  std::uint64_t n_vertices = 0;
  if (!get(in, kind) || kind > static_cast<std::uint8_t>(BodyMotion::kPivoting)) return false;
  if (!get(in, n_vertices) || n_vertices > (std::uint64_t{1} << 28)) return false;
  b.kind_ = static_cast<BodyMotion>(kind);
  b.mesh_.vertices.resize(n_vertices);
  bool ok = true;
  for (Eigen::Vector3d& v : b.mesh_.vertices) ok = ok && get_eigen(in, v);
  ok = ok && get(in, b.mesh_.triangles);
  if (!ok) return false;
  for (const auto& t : b.mesh_.triangles) {
    for (int v : t) {
      if (v < 0 || static_cast<std::uint64_t>(v) >= n_vertices) return false;
    }
  }
  // finalize() recomputes normals and the triangle grid from the same vertices in the same
  // order, so they come out identical to the saved body's.
  b.mesh_.finalize();
  // The per-triangle split is not saved: the next step's move_bodies() clears it before the
  // contacts fill it again, and only results read between those use it.
  b.size_triangle_loads();
  ok = get_eigen(in, b.position0_) && get_eigen(in, b.position_) && get_eigen(in, b.rotation0_) &&
       get_eigen(in, b.rotation_) && get(in, b.time_);
  ok = ok && get_eigen(in, b.kinematic_.velocity) && get_eigen(in, b.kinematic_.angular_velocity);
  ok = ok && get(in, b.translating_.mass) && get_eigen(in, b.translating_.velocity) &&
       get_eigen(in, b.translating_.axis) && get_eigen(in, b.translating_.external_force);
  ok = ok && get_eigen(in, b.pivot_.pivot) && get_eigen(in, b.pivot_.axis);
  for (double* d : {&b.pivot_.stiffness, &b.pivot_.damping, &b.pivot_.inertia, &b.pivot_.angle, &b.pivot_.angular_rate}) {
    ok = ok && get(in, *d);
  }
  ok = ok && get_eigen(in, b.pivot_.carrier_velocity) && get(in, b.pivot_.coupling_steps) && get(in, b.pivot_.substeps);
  RotationalOscillator& o = b.oscillator_;
  for (double* d : {&o.stiffness, &o.damping, &o.inertia, &o.angle, &o.rate, &o.load_work, &o.damping_work}) {
    ok = ok && get(in, *d);
  }
  std::uint8_t started = 0, exchanged = 0;
  ok = ok && get(in, started) && get(in, exchanged) && get(in, b.steps_since_exchange_);
  for (double* d : {&b.time_at_exchange_, &b.torque_impulse_, &b.load_work_, &b.external_work_, &b.carrier_work_}) {
    ok = ok && get(in, *d);
  }
  ok = ok && get_eigen(in, b.force) && get_eigen(in, b.torque);
  if (!ok) return false;
  b.started_ = started != 0, b.exchanged_ = exchanged != 0;
  *body = std::move(b);
  return true;
}

}  // namespace demcal::solver
