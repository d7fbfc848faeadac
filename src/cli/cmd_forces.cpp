// granpack forces: static contact forces, stress and coordination of a
// given configuration (packing.h5 or LAMMPS dump). Writes summary.json,
// grains.csv (force and torque per grain) and contacts.csv (per contact);
// summary.json carries the equilibrium verdict of the configuration as read
// (measure/equilibrium.h).
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "cli/input_options.h"
#include "cli/run_output.h"
#include "io/atomic_write.h"
#include "workflow/forces_job.h"

namespace granpack::cli {

namespace {

struct ForcesOptions {
  PackingInputOptions input;
  std::string out;
  EquilibriumOptions equilibrium;
};

std::string grains_csv(const Particles& p) {
  std::string out = "id,radius_m,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.id[i], p.radius[i], p.force[i].x(),
                       p.force[i].y(), p.force[i].z(), p.torque[i].x(), p.torque[i].y(), p.torque[i].z());
  return out;
}

std::string contacts_csv(const Particles& p, const std::vector<ContactRecord>& contacts) {
  std::string out = "id_i,id_j,overlap_m,fn_N,ftx_N,fty_N,ftz_N,dx_m,dy_m,dz_m,sliding\n";
  for (const auto& c : contacts)
    out += fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", p.id[c.i], p.id[c.j],
                       c.overlap, c.normal_force, c.tangential_force.x(), c.tangential_force.y(), c.tangential_force.z(),
                       c.branch.x(), c.branch.y(), c.branch.z(), c.sliding ? 1 : 0);
  return out;
}

void run_forces(const ForcesOptions& o) {
  RunOutput out(o.out, "forces");
  InputPacking in = o.input.read();
  System& system = in.state.system;
  const ForcesReport report = forces_report(system, in.state.record, o.input.in, o.equilibrium.tolerances);
  const PackingMeasures& m = report.measures;

  io::write_text_atomically(out.file("grains.csv"), grains_csv(system.particles()));
  io::write_text_atomically(out.file("contacts.csv"), contacts_csv(system.particles(), report.contacts));
  out.write_summary(report.summary);
  fmt::print("forces: {} grains, {} contacts, p = {:.6g} {}, Z = {:.4f} (non-rattler {:.4f}), phi = {:.4f}, {} -> {}\n",
             system.size(), report.contacts.size(), m.pressure, system.dim() == 2 ? "N/m" : "Pa", m.coordination.Z,
             m.coordination.Z_nonrattler, m.packing_fraction, structure_line(report.summary), o.out);
  fmt::print("{}\n", verdict_line("forces", report.verdict));
}

}  // namespace

void add_forces_command(CLI::App& app) {
  auto options = std::make_shared<ForcesOptions>();
  auto* cmd = app.add_subcommand("forces", "Static contact forces, stress and Z of a configuration (packing.h5 or LAMMPS dump)");
  options->input.add_to(*cmd, "2 or 3: the dimension of a LAMMPS dump or data file (default: the file's own: 2D where every grain has z = 0)");
  cmd->add_option("--out", options->out, "output directory (summary.json, grains.csv, contacts.csv)")->required();
  options->equilibrium.add_to(*cmd);
  cmd->callback([options] { run_forces(*options); });
}

}  // namespace granpack::cli
