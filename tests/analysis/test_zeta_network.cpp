// The zeta-network (Eq. (52)) on small jammed packings, 3D and 2D:
// zeta -> infinity gives back the linear response's shear modulus (the
// moduli command's `linear` mu), a cut-off below the smallest force gives
// Z = 0 and mu = 0, and Z(zeta) rises to Z without rattlers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis_support.h"
#include "measure/coordination.h"
#include "measure/zeta_network.h"
#include "response/contact_moduli.h"

namespace granpack {
namespace {

struct Case {
  System packing;
  std::vector<ContactRecord> records;
  Coordination coord;
  LinearResponse response;
  std::vector<VoigtMatrix> per_contact;
};

// N = 200 at 100 kPa (3D) / 10 N/m (2D), balanced to 1e-9.
Case make_case(int dim, double alpha) {
  Case c{testing::frictionless_packing(200, dim, dim == 3 ? 1e5 : 10.0, 5, 1e-9), {}, {}, {}, {}};
  c.records = contact_records(c.packing);
  c.coord = coordination(c.packing.size(), dim, false, c.records);
  LinearResponseOptions o;
  o.alpha = alpha;
  o.keep_relaxation = true;
  c.response = linear_response(c.packing, o);
  if (c.response.ok()) c.per_contact = contact_moduli(c.packing, c.records, c.response);
  return c;
}

const Case& case3(double alpha) {
  static const Case a1 = make_case(3, 1.0);
  static const Case a0 = make_case(3, 0.0);
  return alpha > 0.0 ? a1 : a0;
}
const Case& case2() {
  static const Case c = make_case(2, 1.0);
  return c;
}

// The unbalanced-force term of contact_moduli.h, -sum_g sym(u_g (x) F_g) / V
// with F_g the net normal force of the network contacts on grain g: the
// whole difference between sum_c b_c and B, zero at force balance.
VoigtMatrix unbalanced_term(const Case& c) {
  const LinearResponse& r = c.response;
  const int dim = c.packing.dim(), nv = voigt_size(dim);
  std::vector<Vec3> F(c.packing.size(), Vec3::Zero());
  for (const auto& k : c.records)
    if (r.relaxation_dofs.active[k.i] && r.relaxation_dofs.active[k.j]) {
      F[k.j] += k.normal_force * k.normal;
      F[k.i] -= k.normal_force * k.normal;
    }
  VoigtMatrix out = VoigtMatrix::Zero(nv, nv);
  for (int I = 0; I < nv; ++I) {
    Mat3 t = Mat3::Zero();
    for (std::size_t g = 0; g < c.packing.size(); ++g) {
      Vec3 u = Vec3::Zero();
      for (int a = 0; a < 3; ++a) {
        const int k = r.relaxation_dofs.index[g][static_cast<std::size_t>(a)];
        if (k >= 0) u(a) = r.relaxation(k, I);
      }
      t -= symmetric_outer(u, F[g]) / r.volume;
    }
    for (int J = 0; J < nv; ++J) out(J, I) = t(voigt_pair(dim, J).first, voigt_pair(dim, J).second);
  }
  return out;
}

void check_full_sum(const Case& c, const char* label) {
  ASSERT_TRUE(c.response.ok()) << c.response.message;
  const int dim = c.packing.dim();
  const ZetaNetwork z = zeta_network(c.records, c.per_contact, c.coord, zeta_cutoffs(c.records, 51));
  const ZetaPoint& all = z.points.back();
  EXPECT_EQ(all.contacts, c.records.size());
  const VoigtMatrix& B = c.response.B;
  const double scale = B.cwiseAbs().maxCoeff();
  const VoigtMatrix U = unbalanced_term(c);
  const double entry = (all.sum - B).cwiseAbs().maxCoeff() / scale;
  const double identity = (all.sum - B - U).cwiseAbs().maxCoeff() / scale;
  const Moduli m = moduli_of(all.sum, dim);
  const double mu = std::abs(m.shear - c.response.B_moduli.shear) / std::abs(c.response.B_moduli.shear);
  std::printf("%s: N_c %zu, unbalanced %.2g, |sum b_c - B| / max|B| = %.2g (%.2g after the unbalanced term), mu(inf) %.8g "
              "vs B %.8g (rel %.2g), Z(inf) %.4f\n",
              label, c.records.size(), c.response.unbalanced_force_ratio, entry, identity, m.shear, c.response.B_moduli.shear,
              mu, all.Z);
  // Round-off: each entry sums ~3 N_c terms of either sign, and near
  // jamming the moduli are small differences of the affine and relaxation
  // parts (mu_B ~ mu_affine / 3 at alpha = 1, ~1/30 at 0): 1e-10 of max|B|.
  EXPECT_LT(identity, 1e-10);
  // Without the correction: the unbalanced forces (below 1e-9 of <F>)
  // times the relaxation displacements. Measured 3e-16 (3D, alpha 1),
  // 7.5e-13 (3D, alpha 0: mu_B is 1/130 of mu_B(alpha 1)), 2e-15 (2D): round-off.
  EXPECT_LT(mu, 1e-10);
  EXPECT_DOUBLE_EQ(all.Z, c.coord.Z_nonrattler);
}

TEST(ZetaNetwork, InfiniteCutoffRecoversTheShearModulus3D) {
  check_full_sum(case3(1.0), "3D alpha 1");
  check_full_sum(case3(0.0), "3D alpha 0");
}

TEST(ZetaNetwork, InfiniteCutoffRecoversTheShearModulus2D) { check_full_sum(case2(), "2D alpha 1"); }

TEST(ZetaNetwork, CutoffBelowTheSmallestForceIsEmpty) {
  for (const Case* c : {&case3(1.0), &case2()}) {
    double smallest = INFINITY, mean = 0.0;
    for (const auto& r : c->records) {
      smallest = std::min(smallest, r.force_on_j.norm());
      mean += r.force_on_j.norm();
    }
    mean /= static_cast<double>(c->records.size());
    const ZetaNetwork z = zeta_network(c->records, c->per_contact, c->coord, {0.0, smallest / mean});
    for (const ZetaPoint& p : z.points) {  // |F| < zeta is strict: zeta = min |F| still excludes it
      EXPECT_EQ(p.contacts, 0u);
      EXPECT_EQ(p.Z, 0.0);
      EXPECT_EQ(moduli_of(p.sum, c->packing.dim()).shear, 0.0);
    }
  }
}

TEST(ZetaNetwork, CoordinationRisesMonotonically) {
  const Case& c = case3(1.0);
  const ZetaNetwork z = zeta_network(c.records, c.per_contact, c.coord, zeta_cutoffs(c.records, 101));
  for (std::size_t k = 1; k < z.points.size(); ++k) {
    EXPECT_GE(z.points[k].Z, z.points[k - 1].Z);
    EXPECT_GE(z.points[k].contacts, z.points[k - 1].contacts);
  }
  // The weak network (|F| < <F>) holds more than half of the contacts in a
  // jammed packing (P(f) decays from f = 0: measured about 0.6).
  const ZetaNetwork weak = zeta_network(c.records, c.per_contact, c.coord, {1.0});
  EXPECT_GT(static_cast<double>(weak.points[0].contacts), 0.5 * static_cast<double>(c.records.size()));
  EXPECT_LT(weak.points[0].contacts, c.records.size());
}

}  // namespace
}  // namespace granpack
