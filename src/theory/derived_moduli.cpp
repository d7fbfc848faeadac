#include "theory/derived_moduli.h"

#include <cmath>

#include "theory/acoustics.h"
#include "theory/isotropic.h"

namespace granpack::theory {

nlohmann::json derived_moduli_json(double K, double mu, int dim, double phi, double rho_g) {
  using json = nlohmann::json;
  const bool defined = std::isfinite(K) && std::isfinite(mu) && mu != 0.0;
  json j{{"K_over_mu", defined ? json(K / mu) : json()}, {"poisson", json()}, {"v_p", json()}, {"v_s", json()}};
  if (dim == 3) j["poisson_as_printed_in_paper"] = json();
  if (!defined) return j;
  j["poisson"] = dim == 3 ? poisson_ratio_3d(K, mu) : poisson_ratio_2d(K, mu);
  if (dim != 3) return j;
  j["poisson_as_printed_in_paper"] = poisson_ratio_3d_as_printed(K, mu);
  if (mu > 0.0 && K >= 0.0) {
    const SoundSpeeds v = sound_speeds(K, mu, phi, rho_g);
    j["v_p"] = v.p_wave;
    j["v_s"] = v.s_wave;
  }
  return j;
}

}  // namespace granpack::theory
