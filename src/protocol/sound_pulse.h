// The sound-pulse experiment simulated (beyond the paper; docs/sound.md):
// in a long periodic sample, the grains of a slab at the source plane are
// driven through one raised-cosine displacement
//   u(t) = U (1 - cos(2 pi t / T)) / 2,  0 <= t <= T  (then at rest),
// along the propagation direction (longitudinal) or across it (transverse),
// while every other grain follows the packing's own contact law (velocity
// Verlet, no global damping). The wave leaves the source on both sides; the
// signal of a plane at distance x is the mean displacement along the
// polarisation of the network grains (rattlers excluded) in the slabs at
// +x and -x. Planes lie between half a wavelength and L/2 - 1.25 wavelengths,
// so that no wave that went round the periodic sample reaches a plane
// before the recording ends.
//
// The amplitude is the peak strain of the wave, |du/dx| = U pi / (T v):
// U = strain v T / pi, with v the expected speed and T = wavelength / v.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

#include "dynamics/system.h"

namespace granpack {

enum class Polarisation { longitudinal, transverse };
const char* to_string(Polarisation p);

struct PulseSettings {
  Polarisation polarisation = Polarisation::longitudinal;
  double strain = 1e-6;      // peak strain of the wave (> 0)
  double speed = 0.0;        // expected speed [m/s] (the linear response's)
  double wavelength = 0.0;   // dominant wavelength v T [m]
  double slab = 0.0;         // thickness of the source and recording slabs [m]
  int planes = 24;           // recording planes
  double time_step = 0.0;    // [s]
  int samples_per_period = 40;
  // Record only until the pulse has passed the first `planes_recorded`
  // planes (0: all of them): the short runs of the linearity check.
  int planes_recorded = 0;
  void validate() const;     // InputError naming the setting
};

// Where the experiment happens: propagation along the normal of the cell's
// a2-a3 face (x for a rectangular cell), over the sample length L = V / |a2 x a3|.
struct PulseGeometry {
  double length = 0.0;     // [m]
  Vec3 direction = Vec3::UnitX(), polarisation = Vec3::UnitX();
  std::vector<double> distance;  // of each plane from the source [m]
};
// InputError when the sample is too short: fewer than two wavelengths between the first and last plane.
PulseGeometry pulse_geometry(const System& packing, const PulseSettings& settings);

struct PulseRecord {
  PulseGeometry geometry;
  double period = 0.0;                   // T [s]
  double displacement_amplitude = 0.0;   // U [m], signed (the sign of the pulse)
  std::vector<double> time;              // sample times [s]
  Eigen::MatrixXd signal;                // samples x planes: mean displacement along the polarisation [m]
  std::vector<std::size_t> plane_grains; // network grains in each plane's two slabs
  std::size_t source_grains = 0;
  std::uint64_t steps = 0;
  double seconds = 0.0;
};

// What every engine runs alike for one pulse (sign +1 or -1; 0: the
// source slab held still, which records the packing's own motion, the
// background): the slabs, the source's motion and the sampling.
struct PulsePlan {
  PulseGeometry geometry;
  double period = 0.0;                            // T [s]
  double displacement_amplitude = 0.0;            // U [m], signed
  std::vector<std::size_t> source;                // the driven grains
  std::vector<std::vector<std::size_t>> planes;   // network grains in each plane's two slabs
  std::uint64_t steps = 0;                        // time steps of the run
  std::uint64_t stride = 1;                       // steps between samples; the first at step 0
  double time_step = 0.0;                         // [s]
  double displacement(double t) const;            // u(t) of the source [m]
};
// A copy of the packing where every pulse starts: at rest, its grain order
// fixed (the slabs are index lists), its forces primed.
System pulse_start(const System& packing);
// `start` as pulse_start returns it. InputError for a slab without grains.
PulsePlan plan_pulse(const System& start, const PulseSettings& settings, int sign);
// The record of a run sampled at steps 0, stride, 2 stride, ... (signal: samples x planes).
PulseRecord pulse_record(const PulsePlan& plan, Eigen::MatrixXd signal, double seconds);

// Runs one pulse on a copy of the packing, which should be at equilibrium
// (the caller checks), with granpack's own velocity Verlet.
// progress(fraction done) is called now and then.
PulseRecord run_pulse(const System& packing, const PulseSettings& settings, int sign = 1,
                      const std::function<void(double)>& progress = {});

// Who integrates the pulses of a sound experiment: granpack itself
// (BuiltInPulseEngine, run_pulse) or LAMMPS (protocol/lammps_pulse.h).
class PulseEngine {
 public:
  virtual ~PulseEngine() = default;
  virtual const char* name() const = 0;
  // InputError where this engine cannot run pulses on `packing` (its law or its state).
  virtual void check(const System& packing) const = 0;
  virtual PulseRecord run(const System& packing, const PulseSettings& settings, int sign,
                          const std::function<void(double)>& progress) = 0;
};

class BuiltInPulseEngine final : public PulseEngine {
 public:
  const char* name() const override { return "granpack"; }
  void check(const System&) const override {}
  PulseRecord run(const System& packing, const PulseSettings& settings, int sign,
                  const std::function<void(double)>& progress) override {
    return run_pulse(packing, settings, sign, progress);
  }
};

}  // namespace granpack
