// Grain state as a struct of arrays (one contiguous array per field).
// velocity is the peculiar velocity, relative to the affine flow of the
// cell (docs/physics.md "Damping"); force and torque hold the contact
// forces of the last evaluation (damping is applied by the integrator, not
// stored).
#pragma once

#include <cstddef>
#include <vector>

#include "core/material.h"
#include "core/types.h"

namespace granpack {

struct Particles {
  std::vector<Index> id;  // stable identity, survives reordering
  std::vector<double> radius, mass, inertia;
  std::vector<Vec3> position, velocity, omega, force, torque;

  std::size_t size() const { return radius.size(); }
  void resize(std::size_t n);
  // m = rho 4/3 pi R^3 and I = 2/5 m R^2 (solid spheres, also in 2D mode).
  void assign_mass(const Material& material);
  // Volume of a grain of radius R (3D) or its cross-section area (2D).
  static double grain_volume(double R, int dim);
  // Sum of grain volumes (3D) or cross-section areas (2D); overlaps counted.
  double solid_volume(int dim) const;
  double min_radius() const;
  double max_radius() const;
  double mean_radius() const;
  // Reorders every array so that new index k holds old index order[k].
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace granpack
