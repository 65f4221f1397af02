#include "methods/olfati_saber/olfati_saber.hpp"

#include <cmath>
#include <numbers>

namespace flocksim {

double sigma_norm(double s, double epsilon) { return (std::sqrt(1.0 + epsilon * s * s) - 1.0) / epsilon; }

double sigma_norm(const Vec3& z, double epsilon) { return sigma_norm(z.norm(), epsilon); }

Vec3 sigma_grad(const Vec3& z, double epsilon) { return z / std::sqrt(1.0 + epsilon * z.squaredNorm()); }

double sigma_1(double s) { return s / std::sqrt(1.0 + s * s); }

Vec3 sigma_1(const Vec3& z) { return z / std::sqrt(1.0 + z.squaredNorm()); }

double bump(double s, double h) {
  if (s < 0.0) return 0.0;
  if (s < h) return 1.0;
  if (s <= 1.0) return 0.5 * (1.0 + std::cos(std::numbers::pi * (s - h) / (1.0 - h)));
  return 0.0;
}

double action(double s, double a, double b) {
  const double c = std::abs(a - b) / std::sqrt(4.0 * a * b);
  return 0.5 * ((a + b) * sigma_1(s + c) + (a - b));
}

double phi_alpha(double s, const OlfatiSaberParams& p) {
  const double r_alpha = sigma_norm(p.r, p.epsilon);
  const double d_alpha = sigma_norm(p.d, p.epsilon);
  return bump(s / r_alpha, p.h_alpha) * action(s - d_alpha, p.a, p.b);
}

double phi_beta(double s, const OlfatiSaberParams& p) {
  const double d_b = sigma_norm(p.d_beta, p.epsilon);
  return bump(s / d_b, p.h_beta) * (sigma_1(s - d_b) - 1.0);
}

Vec3 olfati_saber_acceleration(const OlfatiSaberParams& p, const GammaAgent& gamma, const Observation& obs) {
  // A double integrator always reports its velocity; an observation without one
  // (another kinematics, a synthetic test) is read as at rest rather than refused.
  const Vec3 p_i = obs.velocity.value_or(Vec3::Zero());
  // Algorithms 1 and 2 have unit α gains; Algorithm 3 weighs each term (C.1).
  const bool full = p.algorithm == 3;
  const double c1a = full ? p.c1_alpha : 1.0;
  const double c2a = full ? damping(p.c1_alpha, p.c2_alpha) : 1.0;
  const double r_alpha = sigma_norm(p.r, p.epsilon);

  Vec3 u_alpha = Vec3::Zero();
  for (const NeighbourReading& n : obs.neighbours) {
    if (!(n.distance < p.r)) continue;  // N_i = { j : ‖q_j − q_i‖ < r }
    const double s = sigma_norm(n.relative_position, p.epsilon);
    u_alpha += c1a * phi_alpha(s, p) * sigma_grad(n.relative_position, p.epsilon);
    u_alpha += c2a * bump(s / r_alpha, p.h_alpha) * (n.velocity - p_i);  // a_ij (p_j − p_i)
  }
  if (p.algorithm == 1) return u_alpha;

  // β-agents: each echo q̂ is the closest obstacle point, its normal a the
  // tangent plane's; the wall projection gives p̂ = (I − a aᵀ) p_i (C.1, every shape).
  Vec3 u_beta = Vec3::Zero();
  if (full) {
    const double d_b = sigma_norm(p.d_beta, p.epsilon);
    const double c2b = damping(p.c1_beta, p.c2_beta);
    for (std::size_t k = 0; k < obs.obstacle_echoes.size(); ++k) {
      const Vec3& e = obs.obstacle_echoes[k];  // q̂_ik − q_i
      if (!(e.norm() < p.r_beta)) continue;
      const Vec3 a = k < obs.obstacle_normals.size() ? obs.obstacle_normals[k] : Vec3(-e.normalized());
      const Vec3 p_hat = p_i - a * a.dot(p_i);
      const double s = sigma_norm(e, p.epsilon);
      u_beta += p.c1_beta * phi_beta(s, p) * sigma_grad(e, p.epsilon);
      u_beta += c2b * bump(s / d_b, p.h_beta) * (p_hat - p_i);
    }
  }

  Vec3 u_gamma = Vec3::Zero();
  if (obs.position) {
    const double c1g = p.c1_gamma > 0.0 ? p.c1_gamma : default_c1_gamma(p.algorithm);
    const double c2g = damping(c1g, p.c2_gamma);
    const Vec3 q_r = gamma.q0 + gamma.v * obs.time;
    const Vec3 z = *obs.position - q_r;
    u_gamma = -c1g * (full ? sigma_1(z) : z) - c2g * (p_i - gamma.v);
  }
  return u_alpha + u_beta + u_gamma;
}

OlfatiSaberController::OlfatiSaberController(const OlfatiSaberParams& params, const GammaAgent& gamma)
    : p_(params), gamma_(gamma) {}

void OlfatiSaberController::count(const Observation& obs) {
  alpha_ = beta_ = 0.0;
  for (const NeighbourReading& n : obs.neighbours)
    if (n.distance < p_.r) alpha_ += 1.0;
  if (p_.algorithm == 3)
    for (const Vec3& e : obs.obstacle_echoes)
      if (e.norm() < p_.r_beta) beta_ += 1.0;
}

void OlfatiSaberController::observe_initial(const Observation& obs) { count(obs); }

Decision OlfatiSaberController::decide(const Observation& obs) {
  count(obs);
  Decision d;
  d.command.acceleration = olfati_saber_acceleration(p_, gamma_, obs);
  return d;
}

void OlfatiSaberController::status(std::span<double> out) const {
  out[0] = alpha_;
  out[1] = beta_;
}

}  // namespace flocksim
