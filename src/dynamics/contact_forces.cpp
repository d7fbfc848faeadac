// The hot loop: contact forces over the half neighbour list.
// Pass 1 (parallel over fixed blocks of rows) evaluates every listed pair
// with the one-contact law of contact/pair_kernel.h and stores the pair's
// force and torque arm; block totals (stress, contact count) are summed in
// block order. Pass 2 (parallel over grains) gathers each grain's force in
// a fixed order (its own row, then the pairs where it is the partner).
// Neither pass depends on the thread count, so results are bitwise
// reproducible with any number of threads: same seed, same bits.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "contact/pair_kernel.h"
#include "dynamics/parallel.h"
#include "dynamics/thread_governor.h"
#include "dynamics/system.h"

namespace granpack {

namespace {

constexpr std::size_t kForceBlock = 256;  // rows per work unit (fixed: determinism)

// The blocks [first, last) that thread `part` of `parts` runs in pass 1:
// contiguous runs holding about equal numbers of pairs, since the pass costs
// per pair and rows own unequal shares of the pairs. (The grains are sorted
// by bin, so a row owns its pairs towards later bins, and the rows of the
// first slab of bins also own those across the periodic boundary: with
// equal runs of rows the first thread had the larger share of the pass's
// time: bench/results/2026-12-25-choices-in-the-code.md, "Pass 1 split by pair count".)
// Which thread runs a block does not change its results.
std::pair<std::size_t, std::size_t> pair_balanced_blocks(const std::uint32_t* row, std::size_t n, std::size_t blocks,
                                                         int part, int parts) {
  const double pairs = row[n];
  const auto boundary = [&](int k) -> std::size_t {
    if (k >= parts) return blocks;
    const double target = pairs * k / parts;
    std::size_t lo = 0, hi = blocks;  // the first block whose first pair is at or past the target
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (row[mid * kForceBlock] < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  return {boundary(part), boundary(part + 1)};
}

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
  Mat3 H;  // the cell matrix: image c of pair p is shifted by H n (pair_list.h's code)
  const double *R, *pair_R, *pair_contact, *pair_inv_m, *pair_inv_R;
  const std::uint32_t *row, *owner, *partner;
  const std::uint8_t* image;
  Vec3* hist;
  MicroslipState* slip;  // nullptr unless the law is microslip
  Vec3 *pf, *pt;
  ContactLaw law;
  double dt;
  bool strained;
  Mat3 de;
};

// Pass 1 with the reference kernel (pair_kernel.h contact_force), for every law.
void evaluate_pairs(const PairPass& in, std::vector<BlockTotals>& totals, int threads) {
  const std::size_t n = in.n;
  const std::size_t blocks = totals.size();
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto [first_block, last_block] =
        pair_balanced_blocks(in.row, n, blocks, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t blk = first_block; blk < last_block; ++blk) {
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
          const PairForce f = contact_force(in.law, PairGeometry{overlap, in.pair_R[p]}, nrm, motion, in.hist[p],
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
          acc.max_overlap_ratio = std::max(acc.max_overlap_ratio, overlap * in.pair_inv_R[p]);
          // Normal stiffness along r is (1/2) dF_n/dxi; the pair's reduced mass sets its frequency.
          acc.max_frequency2 = std::max(acc.max_frequency2, 0.5 * f.normal_stiffness * in.pair_inv_m[p]);
        }
      }
      totals[blk] = acc;
    }
  }
}

// Pass 1 for the Hertz law, frictionless (PairKernel::HertzFrictionless) or
// with the no-slip Mindlin spring (PairKernel::HertzMindlin): the arithmetic
// of contact_force for that law, in its order, written without branches over
// all the pairs of a block's rows (PairList::owner names each pair's row),
// so that the compiler evaluates several at a time (with AVX-512, eight).
// Per grain it gathers only positions (and, with the spring, velocities,
// spins and radii): the contact distance is a per-pair constant, and the
// image shift is decoded from its code in arithmetic, which costs less than
// a gather of its three components from the 27-entry table. 32-bit indices
// and no errno from sqrt (-fno-math-errno): without both GCC leaves the
// loop scalar (pair counts stay below 2^31)
// (bench/results/2026-12-25-choices-in-the-code.md, "The vectorised Hertz pass").
// The spring's two branches are selections: carried into the tangent plane
// it keeps its magnitude (scale sqrt(|F_t|^2 / |t|^2), exactly 1 where F_t
// already lies in the plane, as the reference's early return), and the
// Coulomb cap scales by limit / |F_t| or by exactly 1. A
// pair apart gets xi = 0, so no normal force, and its spring, force and arm
// are zeroed, as in the reference. The block's totals are summed lane by
// lane and then added: a fixed order for any thread count, though not the
// reference's, so the stress agrees with it to round-off.
template <bool Tangential, bool Strained>
void evaluate_hertz_pairs(const PairPass& in, std::vector<BlockTotals>& totals, int threads) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  static_assert(Tangential || !Strained, "the strain of a step only enters the spring");
  const std::size_t n = in.n;
  const std::size_t blocks = totals.size();
  const double* X = reinterpret_cast<const double*>(in.x);
  const double* U = reinterpret_cast<const double*>(in.u);
  const double* Om = reinterpret_cast<const double*>(in.w);
  const double* R = in.R;
  const double* pair_inv_m = in.pair_inv_m;
  const double* pair_inv_R = in.pair_inv_R;
  const double* pair_R = in.pair_R;
  const double* pair_contact = in.pair_contact;
  const double h00 = in.H(0, 0), h01 = in.H(0, 1), h02 = in.H(0, 2), h10 = in.H(1, 0), h11 = in.H(1, 1), h12 = in.H(1, 2),
               h20 = in.H(2, 0), h21 = in.H(2, 1), h22 = in.H(2, 2);
  const std::uint32_t* owner = in.owner;
  const std::uint32_t* partner = in.partner;
  const std::uint8_t* image = in.image;
  double* PF = reinterpret_cast<double*>(in.pf);
  double* PT = reinterpret_cast<double*>(in.pt);
  double* H = reinterpret_cast<double*>(in.hist);
  const double k_n = in.law.k_n;
  const double alpha_k_t = in.law.alpha * in.law.k_t;
  const double friction = in.law.friction;
  const double dt = in.dt;
  const Mat3 de = in.de;
  const double e00 = de(0, 0), e01 = de(0, 1), e02 = de(0, 2), e10 = de(1, 0), e11 = de(1, 1), e12 = de(1, 2), e20 = de(2, 0),
               e21 = de(2, 1), e22 = de(2, 2);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto [first_block, last_block] =
        pair_balanced_blocks(in.row, n, blocks, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t blk = first_block; blk < last_block; ++blk) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, s5 = 0.0, overlap_ratio = 0.0, frequency2 = 0.0;
      std::size_t contacts = 0;
      const int first = static_cast<int>(in.row[blk * kForceBlock]);
      const int last = static_cast<int>(in.row[std::min(n, (blk + 1) * kForceBlock)]);
#pragma omp simd reduction(+ : s0, s1, s2, s3, s4, s5, contacts) reduction(max : overlap_ratio, frequency2)
      for (int p = first; p < last; ++p) {
        const int i = static_cast<int>(owner[p]), j = static_cast<int>(partner[p]);
        // 1. geometry. The image shift H n, decoded in arithmetic rather
        // than gathered from a table: n in {-1, 0, 1}, so each product is
        // exact and the sums, in Cell::image_shift's order, give its bits.
        // (code / 9 and rest / 3 as multiply-shifts, exact for codes 0..26.)
        const int code = image[p];
        const int q0 = (code * 57) >> 9, rest = code - 9 * q0, q1 = (rest * 11) >> 5;
        const double m0 = q0 - 1, m1 = q1 - 1, m2 = rest - 3 * q1 - 1;
        const double d0 = X[3 * j] - X[3 * i] + (h00 * m0 + h01 * m1 + h02 * m2),
                     d1 = X[3 * j + 1] - X[3 * i + 1] + (h10 * m0 + h11 * m1 + h12 * m2),
                     d2 = X[3 * j + 2] - X[3 * i + 2] + (h20 * m0 + h21 * m1 + h22 * m2);
        const double r2 = d0 * d0 + d1 * d1 + d2 * d2;
        const double contact = pair_contact[p];
        const bool touching = r2 < contact * contact;
        const double r = std::sqrt(r2);
        const double inv_r = 1.0 / r;
        const double n0 = d0 * inv_r, n1 = d1 * inv_r, n2 = d2 * inv_r;
        const double xi = touching ? 0.5 * (contact - r) : 0.0;
        const double sqrt_R_xi = std::sqrt(pair_R[p] * xi);
        // 3. normal elastic (no damping: step 4 is the reference kernel's)
        const NormalForce normal = hertz_normal(k_n, xi, sqrt_R_xi);
        const double fn = normal.force;
        double g0 = -fn * n0, g1 = -fn * n1, g2 = -fn * n2;  // the force on i
        double f0 = 0.0, f1 = 0.0, f2 = 0.0;                 // the spring F_t
        if constexpr (Tangential) {
          // 2. the motion of the pair over the step (PairMotion), then rel =
          // translation - rotation x n and its tangential part.
          const double Ri = R[i], Rj = R[j];
          double t0 = (U[3 * j] - U[3 * i]) * dt, t1 = (U[3 * j + 1] - U[3 * i + 1]) * dt, t2 = (U[3 * j + 2] - U[3 * i + 2]) * dt;
          if constexpr (Strained) {
            t0 += e00 * d0 + e01 * d1 + e02 * d2;
            t1 += e10 * d0 + e11 * d1 + e12 * d2;
            t2 += e20 * d0 + e21 * d1 + e22 * d2;
          }
          const double o0 = (Ri * Om[3 * i] + Rj * Om[3 * j]) * dt, o1 = (Ri * Om[3 * i + 1] + Rj * Om[3 * j + 1]) * dt,
                       o2 = (Ri * Om[3 * i + 2] + Rj * Om[3 * j + 2]) * dt;
          const double rel0 = t0 - (o1 * n2 - o2 * n1), rel1 = t1 - (o2 * n0 - o0 * n2), rel2 = t2 - (o0 * n1 - o1 * n0);
          const double rel_n = rel0 * n0 + rel1 * n1 + rel2 * n2;
          const double rt0 = rel0 - rel_n * n0, rt1 = rel1 - rel_n * n1, rt2 = rel2 - rel_n * n2;
          // 5. the stored spring carried into the tangent plane
          // (rotate_into_tangent_plane), then the Mindlin increment.
          const double h0 = H[3 * p], h1 = H[3 * p + 1], h2 = H[3 * p + 2];
          const double along = h0 * n0 + h1 * n1 + h2 * n2;
          const double p0 = h0 - along * n0, p1 = h1 - along * n1, p2 = h2 - along * n2;
          const double plane2 = p0 * p0 + p1 * p1 + p2 * p2;
          const double keep = plane2 > 0.0 ? std::sqrt((h0 * h0 + h1 * h1 + h2 * h2) / plane2) : 0.0;
          const double k_tangential = mindlin_stiffness(alpha_k_t, sqrt_R_xi);
          f0 = p0 * keep + k_tangential * rt0;
          f1 = p1 * keep + k_tangential * rt1;
          f2 = p2 * keep + k_tangential * rt2;
          // 6. the Coulomb cap (coulomb_cap)
          const double limit = friction * fn;
          const double spring2 = f0 * f0 + f1 * f1 + f2 * f2;
          const double cap = spring2 > limit * limit ? limit / std::sqrt(spring2) : 1.0;
          const double stored = touching ? cap : 0.0;
          f0 *= stored;
          f1 *= stored;
          f2 *= stored;
          // 8. the force (no damping: step 7 is the reference kernel's)
          g0 += f0;
          g1 += f1;
          g2 += f2;
        }
        PF[3 * p] = g0;
        PF[3 * p + 1] = g1;
        PF[3 * p + 2] = g2;
        if constexpr (Tangential) {  // 8. the torque arm; frictionless: no spring and no arm to store (System::set_law)
          H[3 * p] = f0;
          H[3 * p + 1] = f1;
          H[3 * p + 2] = f2;
          PT[3 * p] = n1 * f2 - n2 * f1;  // the torque arm n x F_t
          PT[3 * p + 1] = n2 * f0 - n0 * f2;
          PT[3 * p + 2] = n0 * f1 - n1 * f0;
        }
        // Love–Weber (Eq. (27)): d (x) f_j with f_j = -f_i, compressive positive.
        s0 += d0 * -g0;
        s1 += d1 * -g1;
        s2 += d2 * -g2;
        s3 += 0.5 * (d0 * -g1 + d1 * -g0);
        s4 += 0.5 * (d0 * -g2 + d2 * -g0);
        s5 += 0.5 * (d1 * -g2 + d2 * -g1);
        contacts += touching ? 1 : 0;
        overlap_ratio = std::max(overlap_ratio, xi * pair_inv_R[p]);
        frequency2 = std::max(frequency2, 0.5 * normal.stiffness * pair_inv_m[p]);
      }
      BlockTotals& acc = totals[blk];
      acc.s[0] = s0;
      acc.s[1] = s1;
      acc.s[2] = s2;
      acc.s[3] = s3;
      acc.s[4] = s4;
      acc.s[5] = s5;
      acc.contacts = contacts;
      acc.max_overlap_ratio = overlap_ratio;
      acc.max_frequency2 = frequency2;
    }
  }
}

// Pass 2: each grain's force, and where tangential forces act its torque,
// summed in a fixed order: its own row, then the pairs where it is the
// partner (PairList's transpose).
template <bool Torques>
void gather_pair_forces(const PairList& pl, const PairPass& in, Vec3* F, Vec3* T, int threads) {
  const std::size_t n = in.n;
  const Vec3* pf = in.pf;
  const Vec3* pt = in.pt;
  const std::uint32_t* row = in.row;
  const std::uint32_t* pbegin = pl.partner_begin.data();
  const std::uint32_t* ppairs = pl.partner_pairs.data();
  const double* R = in.R;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    for (std::uint32_t p = row[i]; p < row[i + 1]; ++p) {
      f += pf[p];
      if constexpr (Torques) t += pt[p];
    }
    for (std::uint32_t k = pbegin[i]; k < pbegin[i + 1]; ++k) {
      const std::uint32_t p = ppairs[k];
      f -= pf[p];
      if constexpr (Torques) t += pt[p];
    }
    F[i] = f;
    T[i] = R[i] * t;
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
  in.pair_inv_m = pair_inverse_mass_sum_.data();
  in.pair_inv_R = pair_largest_inverse_radius_.data();
  in.pair_R = pair_reduced_radius_.data();
  in.pair_contact = pair_contact_distance_.data();
  in.H = cell_.matrix();
  in.row = pl.row_begin.data();
  in.owner = pl.owner.data();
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
  // (bench/results/2026-12-25-choices-in-the-code.md, "No allocation per force evaluation").
  thread_local std::vector<BlockTotals> totals;
  totals.assign((n + kForceBlock - 1) / kForceBlock, BlockTotals{});
  const int threads = parallel_threads(n);  // both passes
  switch (kernel_override_ ? *kernel_override_ : pair_kernel_for(law_)) {
    case PairKernel::HertzFrictionless:
      evaluate_hertz_pairs<false, false>(in, totals, threads);
      break;
    case PairKernel::HertzMindlin:
      if (in.strained)
        evaluate_hertz_pairs<true, true>(in, totals, threads);
      else
        evaluate_hertz_pairs<true, false>(in, totals, threads);
      break;
    case PairKernel::Reference:
      evaluate_pairs(in, totals, threads);
      break;
  }

  if (law_.has_tangential())
    gather_pair_forces<true>(pl, in, particles_.force.data(), particles_.torque.data(), threads);
  else  // no pass stored a torque arm
    gather_pair_forces<false>(pl, in, particles_.force.data(), particles_.torque.data(), threads);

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
