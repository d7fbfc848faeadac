// A System is the state of a simulation (cell, grains, contact history)
// plus the description of how grains interact (contact law) and the
// neighbour list that finds the contacts. It computes contact forces,
// torques and the contact stress; integrators and protocols drive it.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "contact/contact_law.h"
#include "contact/microslip.h"
#include "core/cell.h"
#include "core/particles.h"
#include "neighbor/verlet_list.h"

namespace granpack {

// What happened to the cell and grains over the step whose forces are being
// computed: the tangential springs integrate this motion.
struct StepIncrement {
  double dt = 0.0;                // 0: a static evaluation (no spring increment, no damping)
  Mat3 strain = Mat3::Zero();     // affine strain increment de applied in this step
  bool has_strain = false;
};

// Totals of one force evaluation (deterministic: fixed-order block sums).
struct ForceSummary {
  Mat3 stress = Mat3::Zero();   // Love–Weber contact stress, compressive positive [Pa] (2D: [N/m])
  std::size_t contacts = 0;
  double max_overlap_ratio = 0.0;     // max over contacts of xi / min(R_i, R_j)
  double max_contact_frequency2 = 0.0;  // max over contacts of k (1/m_i + 1/m_j) [1/s^2]
  double pressure(int dim) const { return stress.trace() / dim; }
};

// The pair passes (dynamics/contact_forces.cpp): a vectorised one per common
// law, with nothing to test per pair; the reference kernel
// (contact/pair_kernel.h) decides each part from the law and serves every other law.
enum class PairKernel { Reference, HertzFrictionless, HertzMindlin };
PairKernel pair_kernel_for(const ContactLaw& law);

class System {
 public:
  System(Cell cell, Particles particles, ContactLaw law, double skin);

  Cell& cell() { return cell_; }
  const Cell& cell() const { return cell_; }
  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const ContactLaw& law() const { return law_; }
  // Changing the law keeps the history; callers reset it when the tangential part starts afresh.
  void set_law(const ContactLaw& law);
  int dim() const { return cell_.dim(); }
  std::size_t size() const { return particles_.size(); }

  const VerletList& neighbors() const { return list_; }
  // Tangential spring force of each listed pair (force on the row grain i).
  const std::vector<Vec3>& history() const { return history_; }
  // Microslip state of each listed pair (Appendix A law only; else empty).
  const std::vector<MicroslipState>& microslip() const { return slip_; }
  void clear_history();  // fresh springs: F_t = 0 and no microslip history

  // Rebuilds the list if any pair could have come into contact unseen.
  // Returns true if it rebuilt.
  bool update_neighbors();
  // Wraps positions into the cell, optionally sorts grains spatially,
  // rebuilds the list and carries the history across.
  void rebuild_neighbors();
  // Rebuilds the list from a stored reference (reading a state file),
  // so that the pair order, and hence every later bit, matches the run that wrote it.
  void restore_neighbors(const Mat3& reference_matrix, const std::vector<Vec3>& reference_reduced,
                         std::uint64_t builds);
  // Replaces the history by stored contacts (row grain index, partner index,
  // F_t on the row grain); returns how many found no pair in the list.
  struct StoredContact {
    std::uint32_t i, j;
    Vec3 ft;
    MicroslipState slip{};  // seen from the row grain i, like ft
  };
  std::size_t restore_history(const std::vector<StoredContact>& contacts);
  std::vector<StoredContact> stored_history() const;

  // Contact forces and torques into particles().force / torque.
  ForceSummary compute_forces(const StepIncrement& increment);
  // Makes compute_forces use `kernel` (nullopt: pair_kernel_for(law())):
  // tests compare each instantiation with the reference this way.
  void use_pair_kernel(std::optional<PairKernel> kernel) { kernel_override_ = kernel; }
  const ForceSummary& last_forces() const { return summary_; }
  // Sum over contacts of |f| in the last evaluation [N] (on demand: kept
  // out of the hot loop).
  double sum_contact_force() const;

  std::uint64_t neighbor_builds() const { return builds_; }
  // Integration clock, advanced by the integrators.
  std::uint64_t step = 0;
  double time = 0.0;  // [s]
  void set_sort_interval(int every_n_builds) { sort_interval_ = every_n_builds; }

  // Elastic energy in all contacts (static evaluation, history untouched).
  double elastic_energy() const;
  double kinetic_energy() const;

 private:
  Cell cell_;
  Particles particles_;
  ContactLaw law_;
  VerletList list_;
  std::vector<Vec3> history_;
  std::vector<MicroslipState> slip_;
  bool uses_microslip() const { return law_.tangential == TangentialLaw::Microslip; }
  std::vector<Vec3> pair_force_, pair_torque_;
  // Per-pair constants of the hot loop, refreshed at every list build
  // (grains are reordered then): the reduced radius, the contact distance
  // R_i + R_j, 1/m_i + 1/m_j (the pair's frequency) and max(1/R_i, 1/R_j)
  // (its overlap ratio), read in order instead of gathered from both grains.
  void refresh_pair_constants();
  std::vector<double> pair_reduced_radius_, pair_contact_distance_, pair_inverse_mass_sum_, pair_largest_inverse_radius_;
  ForceSummary summary_;
  std::optional<PairKernel> kernel_override_;
  std::uint64_t builds_ = 0;
  int sort_interval_ = 20;
};

}  // namespace granpack
