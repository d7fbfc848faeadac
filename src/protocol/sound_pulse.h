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

// Runs one pulse (sign +1 or -1; 0: the source slab held still, which
// records the packing's own motion, the background) on a copy of the
// packing, which should be at equilibrium (the caller checks).
// progress(fraction done) is called now and then.
PulseRecord run_pulse(const System& packing, const PulseSettings& settings, int sign = 1,
                      const std::function<void(double)>& progress = {});

}  // namespace granpack
