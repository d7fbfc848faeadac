// The hot loop: contact forces over the half neighbour list.
// Pass 1 (parallel over fixed blocks of rows) evaluates every listed pair
// with the one-contact law of contact/pair_kernel.h and stores the pair's
// force and torque arm; block totals (stress, contact count) are summed in
// block order. Pass 2 (parallel over grains) gathers each grain's force in
// a fixed order (its own row, then the pairs where it is the partner).
// Neither pass depends on the thread count, so results are bitwise
// reproducible with any number of threads: same seed, same bits.
#include <algorithm>
#include <array>
#include <cmath>

#include "contact/pair_kernel.h"
#include "core/parallel.h"
#include "core/thread_governor.h"
#include "dynamics/system.h"

namespace granpack {

namespace {

constexpr std::size_t kForceBlock = 256;  // rows per work unit (fixed: determinism)

struct BlockTotals {
  double s[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy xz yz of sum d (x) f_j
  std::size_t contacts = 0;
  double max_overlap_ratio = 0.0;
  double max_frequency2 = 0.0;
};

}  // namespace

ForceSummary System::compute_forces(const StepIncrement& increment) {
  tick_thread_governor();  // one force evaluation is one step of the governor's clock
  update_neighbors();
  const PairList& pl = list_.pairs();
  const std::size_t n = size();
  const std::size_t pairs = pl.size();
  if (history_.size() != pairs) history_.assign(pairs, Vec3::Zero());
  if (uses_microslip() && slip_.size() != pairs) slip_.assign(pairs, MicroslipState{});
  pair_force_.resize(pairs);
  pair_torque_.resize(pairs);

  std::array<Vec3, 27> shift;
  for (std::uint8_t c = 0; c < 27; ++c) shift[c] = cell_.image_shift(unpack_image(c));

  const Vec3* x = particles_.position.data();
  const Vec3* u = particles_.velocity.data();
  const Vec3* w = particles_.omega.data();
  const double* R = particles_.radius.data();
  const double* inv_m = inverse_mass_.data();
  const double* inv_R = inverse_radius_.data();
  const double* pair_R = pair_reduced_radius_.data();
  const std::uint32_t* row = pl.row_begin.data();
  const std::uint32_t* partner = pl.partner.data();
  const std::uint8_t* image = pl.image.data();
  Vec3* hist = history_.data();
  MicroslipState* slip = uses_microslip() ? slip_.data() : nullptr;
  Vec3* pf = pair_force_.data();
  Vec3* pt = pair_torque_.data();
  const ContactLaw law = law_;
  const double dt = increment.dt;
  const bool strained = increment.has_strain;
  const Mat3 de = increment.strain;

  const std::size_t blocks = (n + kForceBlock - 1) / kForceBlock;
  std::vector<BlockTotals> totals(blocks);

  const int threads = parallel_threads(n);  // both passes
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    BlockTotals acc;
    const std::size_t end = std::min(n, (blk + 1) * kForceBlock);
    for (std::size_t i = blk * kForceBlock; i < end; ++i) {
      const Vec3 xi = x[i];
      const Vec3 ui = u[i];
      const Vec3 Rwi = R[i] * w[i];
      const double Ri = R[i];
      for (std::uint32_t p = row[i]; p < row[i + 1]; ++p) {
        const std::uint32_t j = partner[p];
        const Vec3 d = x[j] - xi + shift[image[p]];
        const double r2 = d.squaredNorm();
        const double Rj = R[j];
        const double contact = Ri + Rj;
        if (r2 >= contact * contact) {
          hist[p].setZero();
          if (slip) slip[p] = MicroslipState{};
          pf[p].setZero();
          pt[p].setZero();
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec3 nrm = d * (1.0 / r);
        PairMotion motion;
        motion.dt = dt;
        motion.translation = (u[j] - ui) * dt;
        if (strained) motion.translation += de * d;
        motion.rotation = (Rwi + Rj * w[j]) * dt;
        const double overlap = 0.5 * (contact - r);
        const PairForce f = contact_force(law, PairGeometry{overlap, pair_R[p]}, nrm, motion, hist[p], slip ? slip + p : nullptr);
        pf[p] = f.on_i;
        pt[p] = f.n_cross_ft;
        // Love–Weber (Eq. (27)): d (x) f_j with f_j = -f_i, compressive positive.
        const Vec3 fj = -f.on_i;
        acc.s[0] += d.x() * fj.x();
        acc.s[1] += d.y() * fj.y();
        acc.s[2] += d.z() * fj.z();
        acc.s[3] += 0.5 * (d.x() * fj.y() + d.y() * fj.x());
        acc.s[4] += 0.5 * (d.x() * fj.z() + d.z() * fj.x());
        acc.s[5] += 0.5 * (d.y() * fj.z() + d.z() * fj.y());
        ++acc.contacts;
        acc.max_overlap_ratio = std::max(acc.max_overlap_ratio, overlap * std::max(inv_R[i], inv_R[j]));
        // Normal stiffness along r is (1/2) dF_n/dxi; the pair's reduced mass sets its frequency.
        acc.max_frequency2 = std::max(acc.max_frequency2, 0.5 * f.normal_stiffness * (inv_m[i] + inv_m[j]));
      }
    }
    totals[blk] = acc;
  }

  Vec3* F = particles_.force.data();
  Vec3* T = particles_.torque.data();
  const std::uint32_t* pbegin = pl.partner_begin.data();
  const std::uint32_t* ppairs = pl.partner_pairs.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    for (std::uint32_t p = row[i]; p < row[i + 1]; ++p) {
      f += pf[p];
      t += pt[p];
    }
    for (std::uint32_t k = pbegin[i]; k < pbegin[i + 1]; ++k) {
      const std::uint32_t p = ppairs[k];
      f -= pf[p];
      t += pt[p];
    }
    F[i] = f;
    T[i] = R[i] * t;
  }

  ForceSummary s;
  double sum[6] = {0, 0, 0, 0, 0, 0};
  for (const BlockTotals& b : totals) {
    for (int k = 0; k < 6; ++k) sum[k] += b.s[k];
    s.contacts += b.contacts;
    s.max_overlap_ratio = std::max(s.max_overlap_ratio, b.max_overlap_ratio);
    s.max_contact_frequency2 = std::max(s.max_contact_frequency2, b.max_frequency2);
  }
  const double inv_v = 1.0 / cell_.volume();
  s.stress << sum[0], sum[3], sum[4], sum[3], sum[1], sum[5], sum[4], sum[5], sum[2];
  s.stress *= inv_v;
  summary_ = s;
  return s;
}

}  // namespace granpack
