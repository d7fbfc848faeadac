// Packings for the linear-response tests: crystals built by hand and small
// jammed random packings relaxed with a test-only FIRE minimiser.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "core/random_gas.h"
#include "dynamics/integrator.h"
#include "dynamics/system.h"
#include "dynamics/time_step.h"
#include "measure/contacts.h"
#include "response/linear_response.h"

namespace granpack::testing {

// FCC crystal of 4 nx ny nz equal spheres of radius R in a rectangular
// periodic cell of nx a x ny a x nz a, nearest-neighbour distance
// a / sqrt 2 = 2 R (1 - overlap_ratio): each of the 12 contacts has half
// overlap xi = R overlap_ratio.
inline System fcc_crystal(const std::array<int, 3>& cells, double R, double overlap_ratio, const ContactLaw& law) {
  const double a = std::sqrt(2.0) * 2.0 * R * (1.0 - overlap_ratio);
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  Particles p;
  p.resize(static_cast<std::size_t>(4 * cells[0] * cells[1] * cells[2]));
  std::size_t k = 0;
  for (int x = 0; x < cells[0]; ++x)
    for (int y = 0; y < cells[1]; ++y)
      for (int z = 0; z < cells[2]; ++z)
        for (const Vec3& b : basis) {
          // offset by a/4 so no grain sits on a cell face
          p.position[k] = a * (Vec3(x, y, z) + b + Vec3(0.25, 0.25, 0.25));
          p.radius[k] = R;
          p.id[k] = static_cast<Index>(k);
          ++k;
        }
  p.assign_mass(Material{});
  const Mat3 H = a * Vec3(cells[0], cells[1], cells[2]).asDiagonal().toDenseMatrix();
  System s(Cell(3, H), std::move(p), law, 0.05 * R);
  prime_forces(s);
  return s;
}
inline System fcc_crystal(int n, double R, double overlap_ratio, const ContactLaw& law) {
  return fcc_crystal({n, n, n}, R, overlap_ratio, law);
}

// Simple cubic lattice (6 contacts per grain, along the axes).
inline System simple_cubic(int n, double R, double overlap_ratio, const ContactLaw& law) {
  const double a = 2.0 * R * (1.0 - overlap_ratio);
  Particles p;
  p.resize(static_cast<std::size_t>(n * n * n));
  std::size_t k = 0;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        p.position[k] = a * (Vec3(x, y, z) + Vec3(0.5, 0.5, 0.5));
        p.radius[k] = R;
        p.id[k] = static_cast<Index>(k);
        ++k;
      }
  p.assign_mass(Material{});
  System s(Cell::cube(3, n * a), std::move(p), law, 0.05 * R);
  prime_forces(s);
  return s;
}

// mean |F_i| over grains / mean |f| over contacts (grains without contacts carry no force).
inline double unbalanced_ratio(const System& s) {
  const auto& F = s.particles().force;
  const std::vector<ContactRecord> contacts = contact_records(s);
  if (contacts.empty()) return INFINITY;
  double sum = 0.0, sum_contact = 0.0;
  for (const auto& f : F) sum += f.norm();
  for (const auto& k : contacts) sum_contact += k.force_on_j.norm();
  return (sum / static_cast<double>(F.size())) / (sum_contact / static_cast<double>(contacts.size()));
}

// FIRE (Bitzek et al., PRL 97, 170201, 2006; their default parameters) at
// fixed cell on the frictionless energy, a test-only minimiser that brings
// a packing to force balance much faster than damped dynamics. The step
// moves no grain by more than 1 % of the smallest radius. Returns the
// unbalanced-force ratio reached.
inline double fire_relax(System& s, double tolerance, std::uint64_t max_steps, std::uint64_t* steps_taken = nullptr) {
  auto& p = s.particles();
  const double dt0 = paper_time_step(0.1, p.min_radius(), Material{});
  const double dt_max = 10.0 * dt0, max_move = 0.01 * p.min_radius();
  double dt = dt0, mix = 0.1;
  int positive = 0;
  for (auto& v : p.velocity) v.setZero();
  s.compute_forces(StepIncrement{});
  double ratio = unbalanced_ratio(s);
  std::uint64_t k = 0;
  for (; k < max_steps && !(ratio < tolerance); ++k) {
    double power = 0.0, vv = 0.0, ff = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      power += p.force[i].dot(p.velocity[i]);
      vv += p.velocity[i].squaredNorm();
      ff += p.force[i].squaredNorm();
    }
    if (power > 0.0) {
      const double scale = ff > 0.0 ? std::sqrt(vv / ff) : 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = (1.0 - mix) * p.velocity[i] + mix * scale * p.force[i];
      if (++positive > 5) {
        dt = std::min(1.1 * dt, dt_max);
        mix *= 0.99;
      }
    } else {
      for (auto& v : p.velocity) v.setZero();
      dt *= 0.5;
      mix = 0.1;
      positive = 0;
    }
    double fastest = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.velocity[i] += dt * p.force[i] / p.mass[i];
      if (s.dim() == 2) p.velocity[i].z() = 0.0;
      fastest = std::max(fastest, p.velocity[i].norm());
    }
    const double shrink = fastest * dt > max_move ? max_move / (fastest * dt) : 1.0;
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += shrink * dt * p.velocity[i];
    s.compute_forces(StepIncrement{});
    if (k % 20 == 0) ratio = unbalanced_ratio(s);
  }
  for (auto& v : p.velocity) v.setZero();
  ratio = unbalanced_ratio(s);
  if (steps_taken) *steps_taken = k;
  return ratio;
}

struct JammedPacking {
  System system;
  double pressure = 0.0;
  double unbalanced = 0.0;  // unbalanced-force ratio at the end
  std::uint64_t fire_steps = 0;
};

// A frictionless bidisperse glass packing (default material) of n grains:
// random overlapping positions at packing fraction phi (just above
// jamming), relaxed with FIRE, then the cell is rescaled isotropically and
// relaxed again until |p / p_target - 1| < 0.1 (a few rounds).
inline JammedPacking jammed_packing(std::size_t n, int dim, double phi, double p_target, std::uint64_t seed,
                                    double tolerance = 1e-9) {
  GasSpec spec;
  spec.n = n;
  spec.dim = dim;
  spec.packing_fraction = phi;
  Random rng(seed);
  Gas g = random_gas(spec, Material{}, rng);
  JammedPacking out{System(g.cell, std::move(g.particles), ContactLaw::frictionless(Material{}), 0.1 * 0.095e-3)};
  Mat3 unit = Mat3::Identity();
  if (dim == 2) unit(2, 2) = 0.0;
  for (int round = 0; round < 12; ++round) {
    std::uint64_t steps = 0;
    out.unbalanced = fire_relax(out.system, tolerance, 200000, &steps);
    out.fire_steps += steps;
    out.pressure = out.system.last_forces().pressure(dim);
    if (std::abs(out.pressure / p_target - 1.0) < 0.1 || round == 11) break;
    // Newton step on p with the affine bulk modulus (>= the relaxed one, so
    // the steps undershoot): dp = -K D de. Unjammed: compress by 0.2 %.
    double e = -0.002;
    if (out.pressure > 1e-3 * p_target) {
      LinearResponseOptions o;
      o.alpha = 0.0;
      e = (out.pressure - p_target) / (dim * linear_response(out.system, o).B_affine_moduli.bulk);
    }
    const Mat3 de = std::clamp(e, -0.01, 0.01) * unit;
    for (auto& x : out.system.particles().position) x = (Mat3::Identity() + de) * x;
    out.system.cell().deform(de);
  }
  return out;
}

}  // namespace granpack::testing
