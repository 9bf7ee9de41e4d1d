#include "solver/rigid_body.h"

#include <cmath>
#include <string>
#include <utility>

namespace demcal::solver {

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
  b.kind_ = BodyMotion::kPivoting;
  b.position0_ = position;
  b.rotation0_ = rotation;
  b.pivot_ = motion;
  if (b.pivot_.axis.squaredNorm() > 0) b.pivot_.axis.normalize();
  b.oscillator_ = {motion.stiffness, motion.damping, motion.inertia, motion.angle, motion.angular_rate, 0, 0};
  b.place();
  return b;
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
