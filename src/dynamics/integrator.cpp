#include "dynamics/integrator.h"

#include "dynamics/parallel.h"
#include "dynamics/step_monitor.h"

namespace granpack {

namespace {

void half_kick(Particles& p, double dt, const GlobalDamping& damping) {
  const double h = 0.5 * dt;
  const std::size_t n = p.size();
  const int threads = parallel_threads(n);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    // One division per grain and quantity, not one per component (Eigen divides componentwise).
    const double inv_m = 1.0 / p.mass[i], inv_I = 1.0 / p.inertia[i];
    p.velocity[i] += h * (inv_m * p.force[i] - damping.translational * p.velocity[i]);
    p.omega[i] += h * (inv_I * p.torque[i] - damping.rotational * p.omega[i]);
  }
}

}  // namespace

void enforce_plane(Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i].z() = 0.0;
    p.omega[i].x() = 0.0;
    p.omega[i].y() = 0.0;
  }
}

ForceSummary prime_forces(System& system) { return system.compute_forces(StepIncrement{}); }

ForceSummary drift(System& system, double dt, const Mat3& strain_increment) {
  Particles& p = system.particles();
  const std::size_t n = p.size();
  const bool strained = !strain_increment.isZero(0.0);
  const Mat3 map = Mat3::Identity() + strain_increment;
  const int threads = parallel_threads(n);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    p.position[i] += p.velocity[i] * dt;
    if (strained) p.position[i] = map * p.position[i];
  }
  if (strained) system.cell().deform(strain_increment);

  StepIncrement increment;
  increment.dt = dt;
  increment.strain = strain_increment;
  increment.has_strain = strained;
  return system.compute_forces(increment);
}

void end_step(System& system, const ForceSummary& summary, double dt) {
  ++system.step;
  system.time += dt;
  if (StepMonitor* monitor = active_step_monitor()) monitor->after_step(system, summary, dt);
}

ForceSummary velocity_verlet_step(System& system, double dt, const Mat3& strain_increment, const GlobalDamping& damping) {
  return velocity_verlet_step(system, dt, strain_increment, damping, DrivenGrains{});
}

ForceSummary velocity_verlet_step(System& system, double dt, const Mat3& strain_increment, const GlobalDamping& damping,
                                  const DrivenGrains& driven) {
  Particles& p = system.particles();
  auto impose = [&] {
    for (std::size_t i : driven.grains) {
      p.velocity[i] = driven.velocity;
      p.omega[i].setZero();
    }
  };
  half_kick(p, dt, damping);
  if (system.dim() == 2) enforce_plane(p);
  impose();
  const ForceSummary summary = drift(system, dt, strain_increment);
  half_kick(p, dt, damping);
  if (system.dim() == 2) enforce_plane(p);
  impose();
  end_step(system, summary, dt);
  return summary;
}

}  // namespace granpack
