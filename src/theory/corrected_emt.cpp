#include "theory/corrected_emt.h"

#include <cmath>

#include "core/error.h"
#include "theory/emt.h"
#include "theory/validate.h"

namespace granpack::theory {

double OffsetPowerLaw::operator()(double p) const { return offset + std::pow(p / scale, exponent); }

double OffsetPowerLaw::log_derivative(double p) const { return exponent * std::pow(p / scale, exponent); }

OffsetPowerLaw paper_Z_of_p_3d() { return {6.0, 10e6, 0.30}; }
OffsetPowerLaw paper_phi_of_p_3d() { return {0.63, 14e9, 0.62}; }
OffsetPowerLaw paper_Z_of_p_2d() { return {4.0, 18e3, 0.28}; }
OffsetPowerLaw paper_phi_of_p_2d() { return {0.835, 32e6, 0.4}; }

namespace {

void require_law(const char* name, const OffsetPowerLaw& law) {
  require_non_negative(std::string(name) + ".offset", law.offset);
  require_positive(std::string(name) + ".scale", law.scale, "pressure scale");
  require_positive(std::string(name) + ".exponent", law.exponent);
}

}  // namespace

CorrectedEmtPoint corrected_emt(const Material& material, const OffsetPowerLaw& Z_of_p,
                                const OffsetPowerLaw& phi_of_p, double alpha, double pressure, int dim,
                                double radius) {
  require_positive("p", pressure, "confining pressure");
  require_law("Z(p)", Z_of_p);
  require_law("phi(p)", phi_of_p);
  if (dim != 2 && dim != 3) throw InputError("dim = " + std::to_string(dim) + ": must be 2 or 3");
  CorrectedEmtPoint out;
  out.pressure = pressure;
  out.Z = Z_of_p(pressure);
  out.phi = phi_of_p(pressure);
  const EmtState state{pressure, out.phi, out.Z, alpha};  // validates phi(p) in (0, 1), Z(p) > 0
  const EmtModuli m = dim == 3 ? emt_3d(material, state) : emt_2d(material, state, radius);
  out.bulk = m.bulk;
  out.shear = m.shear;
  out.log_slope = 1.0 / 3.0 + (2.0 / 3.0) * (Z_of_p.log_derivative(pressure) / out.Z +
                                             phi_of_p.log_derivative(pressure) / out.phi);
  return out;
}

double corrected_emt_high_pressure_exponent(double z_exponent) {
  require_positive("a", z_exponent, "exponent of Z(p)");
  return 1.0 / 3.0 + 2.0 * z_exponent / 3.0;
}

double corrected_emt_crossover_pressure(const OffsetPowerLaw& Z_of_p) {
  require_law("Z(p)", Z_of_p);
  require_positive("Z(p).offset", Z_of_p.offset, "Z_c");
  return Z_of_p.scale * std::pow(Z_of_p.offset, 1.0 / Z_of_p.exponent);
}

}  // namespace granpack::theory
