#include "dynamics/time_step.h"

#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "core/error.h"

namespace granpack {

double paper_time_step(double a, double min_radius, const Material& material) {
  if (!(a > 0.0 && a < 1.0)) throw InputError(fmt::format("time_step_factor a = {}: must lie in (0, 1) (Appendix D)", a));
  return a * min_radius * std::sqrt(material.density / material.shear_modulus);
}

TimeStepCheck check_time_step(double dt, const ForceSummary& forces, double limit) {
  TimeStepCheck c;
  const double omega = std::sqrt(forces.max_contact_frequency2);
  c.dt = dt;
  c.limit = limit;
  c.dt_omega = dt * omega;
  c.safe_dt = omega > 0.0 ? limit / omega : std::numeric_limits<double>::infinity();
  c.ok = c.dt_omega <= limit;
  return c;
}

std::string TimeStepCheck::message() const {
  return ok ? fmt::format("time step {:.4g} s resolves the stiffest contact (dt*omega = {:.3g})", dt, dt_omega)
            : fmt::format("time step {:.4g} s is too large for the stiffest contact (dt*omega = {:.3g} > {}); "
                          "use dt <= {:.4g} s",
                          dt, dt_omega, limit, safe_dt);
}

}  // namespace granpack
