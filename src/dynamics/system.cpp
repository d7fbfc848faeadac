#include "dynamics/system.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "contact/contact_energy.h"
#include "contact/pair_kernel.h"
#include "core/error.h"
#include "dynamics/parallel.h"

namespace granpack {

namespace {

void validate_particles(const Cell& cell, const Particles& p) {
  if (p.size() == 0) throw InputError("N = 0: need at least one grain");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i]))
      throw InputError(fmt::format("grain id {}: radius {} must be a finite number > 0 [m]", p.id[i], p.radius[i]));
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.omega[i].allFinite())
      throw InputError(fmt::format("grain id {}: non-finite position or velocity", p.id[i]));
    if (cell.dim() == 2 && p.position[i].z() != 0.0)
      throw InputError(fmt::format("grain id {}: z = {} but a 2D packing lies in the plane z = 0", p.id[i], p.position[i].z()));
  }
}

}  // namespace

System::System(Cell cell, Particles particles, ContactLaw law, double skin)
    : cell_(std::move(cell)), particles_(std::move(particles)), law_(law), list_(skin) {
  law_.validate();
  if (!(skin >= 0.0) || !std::isfinite(skin)) throw InputError(fmt::format("neighbor skin = {}: must be >= 0 [m]", skin));
  validate_particles(cell_, particles_);
}

void System::set_law(const ContactLaw& law) {
  law.validate();
  law_ = law;
  if (!uses_microslip()) slip_.clear();
  // A law without a tangential part keeps no springs: the frictionless pass
  // neither reads nor writes them, so they are zeroed here once.
  if (!law_.has_tangential()) clear_history();
}

void System::clear_history() {
  for (auto& f : history_) f.setZero();
  for (auto& m : slip_) m = MicroslipState{};
}

bool System::update_neighbors() {
  if (!list_.needs_rebuild(cell_, particles_.position, parallel_threads(size()))) return false;
  rebuild_neighbors();
  return true;
}

std::vector<System::StoredContact> System::stored_history() const {
  std::vector<StoredContact> out;
  const PairList& pl = list_.pairs();
  if (history_.size() != pl.size()) return out;
  const bool slip = slip_.size() == pl.size();
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p)
      if (history_[p].squaredNorm() > 0.0 || (slip && slip_[p].normal_previous > 0.0))
        out.push_back({i, pl.partner[p], history_[p], slip ? slip_[p] : MicroslipState{}});
  return out;
}

void System::rebuild_neighbors() {
  std::vector<StoredContact> carried = stored_history();
  const std::size_t n = size();
  cell_.reduce_basis();
  for (auto& x : particles_.position) x = cell_.wrap(x);
  if (dim() == 2)
    for (auto& x : particles_.position) x.z() = 0.0;

  std::vector<Vec3> reduced(n);
  for (std::size_t i = 0; i < n; ++i) reduced[i] = cell_.reduced(particles_.position[i]);
  if (sort_interval_ > 0 && builds_ % static_cast<std::uint64_t>(sort_interval_) == 0) {
    const double cutoff = 2.0 * particles_.max_radius() + list_.skin();
    const std::vector<std::size_t> order = VerletList::spatial_order(cell_, reduced, cutoff);
    std::vector<std::uint32_t> new_index(n);
    for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
    particles_.permute(order);
    std::vector<Vec3> sorted(n);
    for (std::size_t k = 0; k < n; ++k) sorted[k] = reduced[order[k]];
    reduced.swap(sorted);
    for (auto& c : carried) {
      c.i = new_index[c.i];
      c.j = new_index[c.j];
      if (c.i > c.j) {  // the history is the force on the row grain: swapping flips it
        std::swap(c.i, c.j);
        c.ft = -c.ft;
        c.slip = c.slip.swapped();
      }
    }
  }
  list_.build(cell_, reduced, particles_.radius, parallel_threads(size()));
  refresh_pair_constants();
  restore_history(carried);  // pairs that moved out of reach have opened: their history is gone
  ++builds_;
}

void System::restore_neighbors(const Mat3& reference_matrix, const std::vector<Vec3>& reference_reduced,
                               std::uint64_t builds) {
  if (reference_reduced.size() != size()) throw InputError("neighbour reference has the wrong number of grains");
  list_.build(Cell(dim(), reference_matrix), reference_reduced, particles_.radius, parallel_threads(size()));
  refresh_pair_constants();
  history_.assign(list_.pairs().size(), Vec3::Zero());
  slip_.clear();
  builds_ = builds;
}

std::size_t System::restore_history(const std::vector<StoredContact>& contacts) {
  const PairList& pl = list_.pairs();
  const std::size_t n = size();
  history_.assign(pl.size(), Vec3::Zero());
  if (uses_microslip())
    slip_.assign(pl.size(), MicroslipState{});
  else
    slip_.clear();
  std::vector<std::uint32_t> begin(n + 1, 0);
  for (const auto& c : contacts) {
    if (c.i >= n || c.j >= n) throw InputError(fmt::format("contact history refers to grain index {} of {}", std::max(c.i, c.j), n));
    ++begin[c.i + 1];
  }
  for (std::size_t k = 0; k < n; ++k) begin[k + 1] += begin[k];
  std::vector<const StoredContact*> by_row(contacts.size());
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (const auto& c : contacts) by_row[fill[c.i]++] = &c;
  if (!law_.has_tangential()) return 0;  // no springs to carry (set_law)
  std::size_t matched = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p)
      for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k)
        if (by_row[k]->j == pl.partner[p]) {
          history_[p] = by_row[k]->ft;
          if (!slip_.empty()) slip_[p] = by_row[k]->slip;
          ++matched;
          break;
        }
  return contacts.size() - matched;
}

void System::refresh_pair_constants() {
  const PairList& pl = list_.pairs();
  const auto& R = particles_.radius;
  std::vector<double> inverse_mass(size()), inverse_radius(size());
  for (std::size_t i = 0; i < size(); ++i) {
    inverse_mass[i] = 1.0 / particles_.mass[i];
    inverse_radius[i] = 1.0 / R[i];
  }
  pair_reduced_radius_.resize(pl.size());
  pair_contact_distance_.resize(pl.size());
  pair_inverse_mass_sum_.resize(pl.size());
  pair_largest_inverse_radius_.resize(pl.size());
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p) {
      const std::uint32_t j = pl.partner[p];
      pair_reduced_radius_[p] = reduced_radius(R[i], R[j]);
      pair_contact_distance_[p] = R[i] + R[j];
      pair_inverse_mass_sum_[p] = inverse_mass[i] + inverse_mass[j];
      pair_largest_inverse_radius_[p] = std::max(inverse_radius[i], inverse_radius[j]);
    }
}

double System::sum_contact_force() const {
  double sum = 0.0;
  for (std::size_t p = 0; p < pair_force_.size() && p < list_.pairs().size(); ++p) sum += pair_force_[p].norm();
  return sum;
}

double System::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i)
    e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm() +
         0.5 * particles_.inertia[i] * particles_.omega[i].squaredNorm();
  return e;
}

double System::elastic_energy() const {
  const PairList& pl = list_.pairs();
  const auto& x = particles_.position;
  const auto& R = particles_.radius;
  double e = 0.0;
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p) {
      const std::uint32_t j = pl.partner[p];
      const Vec3 d = x[j] - x[i] + cell_.image_shift(unpack_image(pl.image[p]));
      const double xi = half_overlap(R[i], R[j], d.norm());
      if (xi <= 0.0) continue;
      e += normal_energy(law_, R[i], R[j], xi);
      if (p < history_.size()) e += tangential_energy(law_, R[i], R[j], xi, history_[p]);
    }
  return e;
}

}  // namespace granpack
