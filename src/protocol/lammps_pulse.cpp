#include "protocol/lammps_pulse.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>

#include "core/error.h"
#include "io/atomic_write.h"
#include "io/lammps_chunks.h"
#include "io/lammps_data.h"
#include "io/line_reader.h"
#include "io/process_pool.h"
#include "measure/contacts.h"

namespace granpack {

namespace {

namespace fs = std::filesystem;

// Springs count as empty below this fraction of the mean normal force:
// fresh ones are exactly zero; round-off of a settled state is far below.
constexpr double kEmptySpringRatio = 1e-12;

// Neighbour skin of the deck, in mean radii: a pulse moves grains by
// about strain x wavelength, far less, so the list is never rebuilt.
constexpr double kSkinRadii = 0.1;

std::string quoted(const fs::path& p) { return fmt::format("\"{}\"", p.string()); }

// The deck's pair_coeff for the packing's law (the header's mapping).
std::string pair_coefficients(const ContactLaw& law) {
  // Only E / (1 - nu^2) enters hertz/material's normal force; nu = 0 and
  // the tangential stiffness given explicitly make that the only number.
  const std::string normal = fmt::format("hertz/material {:.17g} 0.0 0.0", law.k_n / 2.0);
  const std::string tangential =
      law.has_tangential()
          ? fmt::format("tangential mindlin/force {:.17g} 0.0 {:.17g}", law.alpha * law.k_t / 2.0, law.friction)
          : std::string("tangential linear_nohistory 0.0 0.0");
  return fmt::format("pair_coeff * * {} {} damping viscoelastic", normal, tangential);
}

// Each grain's planes, as layers: layer m holds every grain's m-th plane
// (1-based; 0 none). One layer unless neighbouring slabs overlap.
std::vector<std::vector<int>> plane_layers(const PulsePlan& plan, std::size_t grains) {
  std::vector<int> memberships(grains, 0);
  std::vector<std::vector<int>> layers;
  for (std::size_t k = 0; k < plan.planes.size(); ++k)
    for (std::size_t i : plan.planes[k]) {
      const auto m = static_cast<std::size_t>(memberships[i]++);
      if (m == layers.size()) layers.emplace_back(grains, 0);
      layers[m][i] = static_cast<int>(k + 1);
    }
  return layers;
}

std::string pulse_name(int run, const PulseSettings& s, int sign) {
  const char* what = sign > 0 ? "plus" : sign < 0 ? "minus" : "background";
  return fmt::format("{:02d}_{}_{:.0e}_{}{}", run, to_string(s.polarisation), s.strain, what,
                     s.planes_recorded > 0 ? "_check" : "");
}

std::string deck(const System& start, const PulsePlan& plan, std::size_t layers, const fs::path& dir) {
  const io::LammpsFrame frame = io::lammps_frame(start.cell());
  const Vec3 u = frame.rotation * plan.geometry.polarisation;  // in LAMMPS's frame
  const double skin = kSkinRadii * start.particles().mean_radius();
  std::string in = fmt::format(
      "# One sound pulse, written by granpack sound --engine lammps (docs/sound.md \"Pulses on LAMMPS\").\n"
      "# Source: {} grains (type 2) moved through u(t) = U (1 - cos(2 pi t / T)) / 2 along ({:.6g}, {:.6g}, {:.6g}),\n"
      "# U = {:.6g} m, T = {:.6g} s; signals: the mean displacement along it of each plane's grains.\n",
      plan.source.size(), u.x(), u.y(), u.z(), plan.displacement_amplitude, plan.period);
  in += "units si\n";
  if (start.dim() == 2) in += "dimension 2\n";
  in += "atom_style sphere\nboundary p p p\ncomm_modify vel yes\natom_modify map yes\n";
  std::string columns;
  for (std::size_t m = 1; m <= layers; ++m) columns += fmt::format(" i_plane{}", m);
  in += fmt::format("fix planes all property/atom{} ghost no\n", columns);
  in += fmt::format("read_data {} fix planes NULL Planes\n", quoted(dir / "packing.data"));
  in += "group source type 2\ngroup mobile subtract all source\n";
  in += "pair_style granular\n" + pair_coefficients(start.law()) + "\n";
  in += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", skin);
  in += fmt::format("timestep {:.17g}\n", plan.time_step);
  // The source's displacement u and velocity (u(t + dt) - u(t)) / dt, as
  // run_pulse imposes them (the velocity enters the tangential springs'
  // increments); its grains do not turn (no nve/sphere), as in run_pulse.
  const auto u_of = [&](const char* time) {
    return fmt::format("{0:.17g}*0.5*(1.0-cos(2.0*PI*({1})/{2:.17g}))*(({1})<{2:.17g})", plan.displacement_amplitude, time,
                       plan.period);
  };
  in += fmt::format("variable u equal \"{}\"\n", u_of("time"));
  in += fmt::format("variable u_before equal \"{}\"\n", u_of("time-dt"));
  in += "variable du equal \"(v_u-v_u_before)/dt\"\n";
  const char* axis[] = {"x", "y", "z"};
  for (int c = 0; c < start.dim(); ++c) {
    in += fmt::format("variable u{} equal \"{:.17g}*v_u\"\n", axis[c], u(c));
    in += fmt::format("variable v{} equal \"{:.17g}*v_du\"\n", axis[c], u(c));
  }
  // 2D: fix move takes no z (enforce2d keeps it)
  in += start.dim() == 3 ? "fix source source move variable v_ux v_uy v_uz v_vx v_vy v_vz\n"
                         : "fix source source move variable v_ux v_uy NULL v_vx v_vy NULL\n";
  in += "fix integrate mobile nve/sphere\n";
  if (start.dim() == 2) in += "fix plane all enforce2d\n";
  in += "compute displacement all displace/atom\n";
  in += fmt::format("variable along atom \"c_displacement[1]*{:.17g}+c_displacement[2]*{:.17g}+c_displacement[3]*{:.17g}\"\n",
                    u.x(), u.y(), u.z());
  for (std::size_t m = 1; m <= layers; ++m) {
    in += fmt::format("compute layer{0} all property/atom i_plane{0}\n", m);
    in += fmt::format("compute chunks{0} all chunk/atom c_layer{0} nchunk once ids once discard yes\n", m);
    in += fmt::format("fix signals{0} all ave/chunk 1 1 {1} chunks{0} v_along file {2} format \" %.17g\"\n", m, plan.stride,
                      quoted(dir / fmt::format("signals_{}.txt", m)));
  }
  in += fmt::format("thermo {}\n", std::max<std::uint64_t>(1, plan.steps / 20));
  in += fmt::format("run {}\n", plan.steps);
  return in;
}

// What stopped the run: LAMMPS's first ERROR line, else the launcher's
// first line of words (mpirun frames its messages in dashes), else the
// last line LAMMPS wrote.
std::string failure_of(const fs::path& log, const fs::path& output) {
  const auto lines = [](const fs::path& file) {
    std::vector<std::string> out;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
      if (line.find_first_not_of(" -=\t") != std::string::npos) out.push_back(line);
    return out;
  };
  const std::vector<std::string> from_log = lines(log), from_output = lines(output);
  for (const auto* said : {&from_log, &from_output})
    for (const std::string& line : *said)
      if (line.rfind("ERROR", 0) == 0) return line;
  if (!from_output.empty()) return from_output.front();
  return from_log.empty() ? "no output" : from_log.back();
}

// signal(sample, plane): each plane's mean over its grains, from the layers' chunk means and counts.
Eigen::MatrixXd read_signals(const PulsePlan& plan, std::size_t layers, const fs::path& dir) {
  const std::uint64_t samples = plan.steps / plan.stride + 1;
  const auto planes = static_cast<Eigen::Index>(plan.planes.size());
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(samples), planes);
  Eigen::MatrixXd count = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(samples), planes);
  for (std::size_t m = 1; m <= layers; ++m) {
    const fs::path file = dir / fmt::format("signals_{}.txt", m);
    const std::vector<io::ChunkFrame> frames = io::read_ave_chunk(file);
    if (frames.size() != samples)
      throw std::runtime_error(fmt::format("{}: {} samples, expected {} (steps 0 to {} every {})", file.string(), frames.size(),
                                           samples, plan.steps, plan.stride));
    for (std::size_t a = 0; a < frames.size(); ++a) {
      const io::ChunkFrame& f = frames[a];
      if (static_cast<std::uint64_t>(f.timestep) != a * plan.stride)
        throw std::runtime_error(fmt::format("{}: sample {} is at step {}, expected {}", file.string(), a, f.timestep, a * plan.stride));
      for (std::size_t c = 0; c < f.chunk.size(); ++c) {
        if (f.chunk[c] < 1 || f.chunk[c] > planes)
          throw std::runtime_error(fmt::format("{}: chunk {} is not a plane (1..{})", file.string(), f.chunk[c], planes));
        const auto a_ = static_cast<Eigen::Index>(a), k = static_cast<Eigen::Index>(f.chunk[c] - 1);
        sum(a_, k) += f.count[c] * f.value[c];
        count(a_, k) += f.count[c];
      }
    }
  }
  // Every plane's grains must all have been counted at every sample: a grain lost by LAMMPS would bias its mean.
  for (Eigen::Index k = 0; k < planes; ++k)
    for (Eigen::Index a = 0; a < sum.rows(); ++a)
      if (count(a, k) != static_cast<double>(plan.planes[static_cast<std::size_t>(k)].size()))
        throw std::runtime_error(fmt::format("{}: plane {} counts {} grains at sample {}, expected {}", dir.string(), k + 1,
                                             count(a, k), a, plan.planes[static_cast<std::size_t>(k)].size()));
  return sum.cwiseQuotient(count);
}

}  // namespace

void LammpsSettings::validate() const {
  if (ranks < 1) throw InputError(fmt::format("LAMMPS ranks = {}: must be >= 1", ranks));
  if (io::find_program(executable).empty())
    throw InputError(fmt::format("LAMMPS '{}' not found: install Debian's package lammps (scripts/install-deps.sh), or name "
                                 "the executable",
                                 executable));
  const std::vector<std::string> launch = io::split_words(launcher);
  if (ranks > 1 && (launch.empty() || io::find_program(launch.front()).empty()))
    throw InputError(fmt::format("MPI launcher '{}' not found for {} ranks: install openmpi-bin (it comes with lammps), or name "
                                 "the launcher",
                                 launcher, ranks));
  if (directory.empty()) throw InputError("LAMMPS pulses: no folder for the decks");
}

LammpsPulseEngine::LammpsPulseEngine(LammpsSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  executable_ = io::find_program(settings_.executable);
  if (settings_.ranks > 1) {
    launcher_options_ = io::split_words(settings_.launcher);
    launcher_ = io::find_program(launcher_options_.front());
    launcher_options_.erase(launcher_options_.begin());
  }
}

void LammpsPulseEngine::check(const System& packing) const {
  const ContactLaw& law = packing.law();
  if (law.normal.kind != NormalLaw::Kind::Hertz)
    throw InputError("sound --engine lammps: the packing's normal law is the power law; the LAMMPS deck runs Hertz only "
                     "(run with the built-in engine)");
  if (law.has_tangential() && law.tangential != TangentialLaw::Mindlin)
    throw InputError(fmt::format("sound --engine lammps: the tangential law is {}; the LAMMPS deck runs Mindlin springs or "
                                 "none (run with the built-in engine)",
                                 to_string(law.tangential)));
  if (law.has_contact_damping())
    throw InputError("sound --engine lammps: the law has contact damping, which the LAMMPS deck does not carry (run with the "
                     "built-in engine)");
  if (!law.has_tangential()) return;
  double largest = 0.0, normal = 0.0;
  const std::vector<ContactRecord> records = contact_records(packing);
  for (const ContactRecord& r : records) {
    largest = std::max(largest, r.tangential_force.norm());
    normal += r.normal_force;
  }
  if (!records.empty() && largest > kEmptySpringRatio * normal / static_cast<double>(records.size()))
    throw InputError(fmt::format(
        "sound --engine lammps: the packing's tangential springs carry force (largest |F_t| {:.3g} of the mean F_n), and a "
        "LAMMPS data file carries no tangential history: LAMMPS would start from other forces. Pulse a frictionless "
        "packing (with or without --alpha), or run with the built-in engine",
        largest * static_cast<double>(records.size()) / normal));
}

PulseRecord LammpsPulseEngine::run(const System& packing, const PulseSettings& s, int sign,
                                   const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  check(packing);
  System start = pulse_start(packing);
  const PulsePlan plan = plan_pulse(start, s, sign);
  const fs::path dir = fs::absolute(settings_.directory) / pulse_name(++runs_, s, sign);
  fs::create_directories(dir);
  const std::vector<std::vector<int>> layers = plane_layers(plan, start.size());
  io::LammpsAtomLabels labels;
  labels.type.assign(start.size(), 1);
  for (std::size_t i : plan.source) labels.type[i] = 2;
  labels.section = "Planes";
  labels.columns = layers;
  io::write_lammps_data(dir / "packing.data", start.cell(), start.particles(), labels);
  io::write_text_atomically(dir / "in.pulse", deck(start, plan, layers.size(), dir));

  std::vector<std::string> arguments;
  fs::path program = executable_;
  if (settings_.ranks > 1) {
    program = launcher_;
    arguments = launcher_options_;
    for (const std::string& a : {std::string("-n"), std::to_string(settings_.ranks), executable_.string()}) arguments.push_back(a);
  }
  for (const std::string a : {"-nocite", "-screen", "none", "-log"}) arguments.push_back(a);
  arguments.push_back((dir / "log.lammps").string());
  arguments.push_back("-in");
  arguments.push_back((dir / "in.pulse").string());
  // One thread per rank; OpenMPI refuses to run as root unless told twice.
  std::vector<std::string> environment{"OMP_NUM_THREADS=1"};
  if (geteuid() == 0) {
    environment.emplace_back("OMPI_ALLOW_RUN_AS_ROOT=1");
    environment.emplace_back("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1");
  }
  if (progress) progress(0.0);
  const fs::path output = dir / "lammps.out";
  const std::vector<io::JobOutcome> outcome =
      io::run_jobs({io::Job{arguments, output}}, io::PoolSettings{program, environment, 1}, {});
  if (!outcome.front().started) throw InputError(fmt::format("LAMMPS: could not start {}", program.string()));
  // A LAMMPS that cannot run the deck (a build without GRANULAR, an MPI
  // that does not start) is this machine's set-up: exit 2, like a missing program.
  if (outcome.front().exit_code != 0)
    throw InputError(fmt::format("LAMMPS failed (exit {}) in {}: {} (log.lammps and lammps.out there)",
                                 outcome.front().exit_code, dir.string(), failure_of(dir / "log.lammps", output)));
  Eigen::MatrixXd signal = read_signals(plan, layers.size(), dir);
  if (progress) progress(1.0);
  return pulse_record(plan, std::move(signal), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace granpack
