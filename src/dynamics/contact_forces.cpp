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

// What pass 1 reads and writes.
struct PairPass {
  std::size_t n;
  std::array<Vec3, 27> shift;
  const Vec3 *x, *u, *w;
  const double *R, *inv_m, *inv_R, *pair_R;
  const std::uint32_t *row, *partner;
  const std::uint8_t* image;
  Vec3* hist;
  MicroslipState* slip;  // nullptr unless the law is microslip
  Vec3 *pf, *pt;
  ContactLaw law;
  double dt;
  bool strained;
  Mat3 de;
};

// Pass 1 with the law's parts fixed at compile time (pair_kernel.h LawParts).
template <class Parts>
void evaluate_pairs(const PairPass& in, std::vector<BlockTotals>& totals, int threads) {
  const std::size_t n = in.n;
  const std::size_t blocks = totals.size();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    BlockTotals acc;
    const std::size_t end = std::min(n, (blk + 1) * kForceBlock);
    for (std::size_t i = blk * kForceBlock; i < end; ++i) {
      const Vec3 xi = in.x[i];
      const Vec3 ui = in.u[i];
      const Vec3 Rwi = in.R[i] * in.w[i];
      const double Ri = in.R[i];
      for (std::uint32_t p = in.row[i]; p < in.row[i + 1]; ++p) {
        const std::uint32_t j = in.partner[p];
        const Vec3 d = in.x[j] - xi + in.shift[in.image[p]];
        const double r2 = d.squaredNorm();
        const double Rj = in.R[j];
        const double contact = Ri + Rj;
        if (r2 >= contact * contact) {
          in.hist[p].setZero();
          if (in.slip) in.slip[p] = MicroslipState{};
          in.pf[p].setZero();
          in.pt[p].setZero();
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec3 nrm = d * (1.0 / r);
        PairMotion motion;
        motion.dt = in.dt;
        motion.translation = (in.u[j] - ui) * in.dt;
        if (in.strained) motion.translation += in.de * d;
        motion.rotation = (Rwi + Rj * in.w[j]) * in.dt;
        const double overlap = 0.5 * (contact - r);
        const PairForce f = contact_force<Parts>(in.law, PairGeometry{overlap, in.pair_R[p]}, nrm, motion, in.hist[p],
                                                 in.slip ? in.slip + p : nullptr);
        in.pf[p] = f.on_i;
        in.pt[p] = f.n_cross_ft;
        // Love–Weber (Eq. (27)): d (x) f_j with f_j = -f_i, compressive positive.
        const Vec3 fj = -f.on_i;
        acc.s[0] += d.x() * fj.x();
        acc.s[1] += d.y() * fj.y();
        acc.s[2] += d.z() * fj.z();
        acc.s[3] += 0.5 * (d.x() * fj.y() + d.y() * fj.x());
        acc.s[4] += 0.5 * (d.x() * fj.z() + d.z() * fj.x());
        acc.s[5] += 0.5 * (d.y() * fj.z() + d.z() * fj.y());
        ++acc.contacts;
        acc.max_overlap_ratio = std::max(acc.max_overlap_ratio, overlap * std::max(in.inv_R[i], in.inv_R[j]));
        // Normal stiffness along r is (1/2) dF_n/dxi; the pair's reduced mass sets its frequency.
        acc.max_frequency2 = std::max(acc.max_frequency2, 0.5 * f.normal_stiffness * (in.inv_m[i] + in.inv_m[j]));
      }
    }
    totals[blk] = acc;
  }
}

}  // namespace

PairKernel pair_kernel_for(const ContactLaw& law) {
  if (law.has_contact_damping() || law.normal.kind != NormalLaw::Kind::Hertz) return PairKernel::Reference;
  if (!law.has_tangential()) return PairKernel::HertzFrictionless;
  if (law.tangential == TangentialLaw::Mindlin) return PairKernel::HertzMindlin;
  return PairKernel::Reference;
}

ForceSummary System::compute_forces(const StepIncrement& increment) {
  tick_thread_governor(size());  // one force evaluation is one step of the governor's clock
  update_neighbors();
  const PairList& pl = list_.pairs();
  const std::size_t n = size();
  const std::size_t pairs = pl.size();
  if (history_.size() != pairs) history_.assign(pairs, Vec3::Zero());
  if (uses_microslip() && slip_.size() != pairs) slip_.assign(pairs, MicroslipState{});
  pair_force_.resize(pairs);
  pair_torque_.resize(pairs);

  PairPass in;
  in.n = n;
  for (std::uint8_t c = 0; c < 27; ++c) in.shift[c] = cell_.image_shift(unpack_image(c));
  in.x = particles_.position.data();
  in.u = particles_.velocity.data();
  in.w = particles_.omega.data();
  in.R = particles_.radius.data();
  in.inv_m = inverse_mass_.data();
  in.inv_R = inverse_radius_.data();
  in.pair_R = pair_reduced_radius_.data();
  in.row = pl.row_begin.data();
  in.partner = pl.partner.data();
  in.image = pl.image.data();
  in.hist = history_.data();
  in.slip = uses_microslip() ? slip_.data() : nullptr;
  in.pf = pair_force_.data();
  in.pt = pair_torque_.data();
  in.law = law_;
  in.dt = increment.dt;
  in.strained = increment.has_strain;
  in.de = increment.strain;

  // Reused from step to step: a per-step allocation and free costs more
  // than its size suggests where glibc trims the heap eagerly
  // (docs/performance.md "Sweeps on Dask").
  thread_local std::vector<BlockTotals> totals;
  totals.assign((n + kForceBlock - 1) / kForceBlock, BlockTotals{});
  const int threads = parallel_threads(n);  // both passes
  switch (kernel_override_ ? *kernel_override_ : pair_kernel_for(law_)) {
    case PairKernel::HertzFrictionless:
      evaluate_pairs<LawParts<Part::Off, Part::Off, Part::Off, Part::On>>(in, totals, threads);
      break;
    case PairKernel::HertzMindlin:
      evaluate_pairs<LawParts<Part::On, Part::Off, Part::Off, Part::On>>(in, totals, threads);
      break;
    case PairKernel::Reference:
      evaluate_pairs<LawParts<>>(in, totals, threads);
      break;
  }

  const Vec3* pf = in.pf;
  const Vec3* pt = in.pt;
  const double* R = in.R;
  const std::uint32_t* row = in.row;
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
