// What a recorded pulse (sound_pulse.h) says (docs/sound.md "Reading the
// signals"): pure functions of the waveforms.
//   arrival times  first break: the first time |s| reaches `threshold` of the
//                  plane's peak |s| (linear interpolation between samples);
//                  peak: the time of the largest |s| (parabola through the
//                  three samples around it). Each speed is 1 / slope of the
//                  least-squares line t(x) over the planes.
//   dispersion     per frequency f in (0, 1.5 / T]: the Fourier transform S_k(f)
//                  of each plane's signal; the phase, unwrapped plane to
//                  plane, falls linearly with x at the rate 2 pi f / v(f)
//                  (phase velocity), and ln |S_k(f)| at the rate a(f)
//                  (attenuation [1/m]); Q(f) = pi f / (a(f) v(f)).
//   amplitude      peak |s| against x, with a_peak from ln(peak) = c - a_peak x.
//   linearity      max over the planes compared of max_t |s_+(t) + s_-(t)| / max_t |s_+(t)|
//                  for the pulses of +strain and -strain, each less the
//                  background s_0 (the source held still): 0 for a linear response.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "protocol/sound_pulse.h"

namespace granpack {

struct LineFit {
  double slope = 0.0, intercept = 0.0;
  double rms_residual = 0.0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct Arrivals {
  double threshold = 0.1;
  std::vector<double> first_break, peak;  // per plane [s]
  std::vector<double> peak_amplitude;     // per plane, max |s| [m]
  double speed_first_break = 0.0, speed_peak = 0.0;  // [m/s]
  LineFit fit_first_break, fit_peak;                  // t = intercept + slope x
  double attenuation_peak = 0.0;                      // a_peak [1/m] (negative: the peak grows)
};
Arrivals arrivals(const PulseRecord& record, double threshold = 0.1);

struct SpectralPoint {
  double frequency = 0.0;       // [Hz]
  double phase_velocity = 0.0;  // [m/s]
  double attenuation = 0.0;     // a(f) [1/m]
  std::optional<double> quality;  // Q(f); none where a(f) <= 0 (no measurable loss)
};
// `count` frequencies evenly spaced in (0, 1.5 / T].
std::vector<SpectralPoint> dispersion(const PulseRecord& record, int count = 15);

// Over the first `planes` planes (0: all); background: the record of sign 0, or none.
double linearity_error(const PulseRecord& plus, const PulseRecord& minus, const PulseRecord* background = nullptr,
                       std::size_t planes = 0);
// max |s_0| / max |s_+ - s_0| over the planes compared: how much of the signal is the packing's own motion.
double background_ratio(const PulseRecord& plus, const PulseRecord& background, std::size_t planes = 0);
// record less the background, sample by sample (the background at least as long).
PulseRecord subtract_background(PulseRecord record, const PulseRecord& background);

}  // namespace granpack
