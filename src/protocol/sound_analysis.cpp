#include "protocol/sound_analysis.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"

namespace granpack {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) throw InputError("fit_line: needs two or more points of x and y");
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) ss += std::pow(y[k] - f.intercept - f.slope * x[k], 2);
  f.rms_residual = std::sqrt(ss / static_cast<double>(n));
  return f;
}

Arrivals arrivals(const PulseRecord& r, double threshold) {
  if (!(threshold > 0.0 && threshold < 1.0)) throw InputError("arrival threshold must lie in (0, 1)");
  Arrivals a;
  a.threshold = threshold;
  const Eigen::Index samples = r.signal.rows();
  std::vector<double> log_peak;
  for (Eigen::Index k = 0; k < r.signal.cols(); ++k) {
    const Eigen::VectorXd s = r.signal.col(k).cwiseAbs();
    Eigen::Index top = 0;
    const double peak = s.maxCoeff(&top);
    double t_peak = r.time[static_cast<std::size_t>(top)];
    if (top > 0 && top + 1 < samples) {
      const double y0 = s(top - 1), y1 = s(top), y2 = s(top + 1), denom = y0 - 2.0 * y1 + y2;
      if (denom < 0.0) t_peak += 0.5 * (y0 - y2) / denom * (r.time[1] - r.time[0]);
    }
    double t_break = r.time[static_cast<std::size_t>(top)];
    for (Eigen::Index j = 0; j <= top; ++j)
      if (s(j) >= threshold * peak) {
        t_break = r.time[static_cast<std::size_t>(j)];
        if (j > 0) {
          const double w = (threshold * peak - s(j - 1)) / (s(j) - s(j - 1));
          t_break = r.time[static_cast<std::size_t>(j - 1)] + w * (r.time[static_cast<std::size_t>(j)] - r.time[static_cast<std::size_t>(j - 1)]);
        }
        break;
      }
    a.first_break.push_back(t_break);
    a.peak.push_back(t_peak);
    a.peak_amplitude.push_back(peak);
    log_peak.push_back(std::log(peak));
  }
  const std::vector<double>& x = r.geometry.distance;
  a.fit_first_break = fit_line(x, a.first_break);
  a.fit_peak = fit_line(x, a.peak);
  a.speed_first_break = 1.0 / a.fit_first_break.slope;
  a.speed_peak = 1.0 / a.fit_peak.slope;
  a.attenuation_peak = -fit_line(x, log_peak).slope;
  return a;
}

std::vector<SpectralPoint> dispersion(const PulseRecord& r, int count) {
  if (count < 1) throw InputError("dispersion: count must be >= 1");
  const std::vector<double>& x = r.geometry.distance;
  const double dt = r.time.size() > 1 ? r.time[1] - r.time[0] : 0.0;
  std::vector<SpectralPoint> out;
  for (int j = 1; j <= count; ++j) {
    SpectralPoint sp;
    sp.frequency = 1.5 / r.period * j / count;
    const double w = 2.0 * std::numbers::pi * sp.frequency;
    std::vector<double> phase, log_amp;
    double previous = 0.0;
    for (Eigen::Index k = 0; k < r.signal.cols(); ++k) {
      std::complex<double> S = 0.0;
      for (std::size_t a = 0; a < r.time.size(); ++a)
        S += r.signal(static_cast<Eigen::Index>(a), k) * std::polar(dt, -w * r.time[a]);
      // e^{-i w t} of a wave u(t - x/v) gives arg S = -w x / v: unwrap plane to plane.
      double ph = std::arg(S);
      if (!phase.empty()) {
        while (ph - previous > std::numbers::pi) ph -= 2.0 * std::numbers::pi;
        while (ph - previous < -std::numbers::pi) ph += 2.0 * std::numbers::pi;
      }
      previous = ph;
      phase.push_back(ph);
      log_amp.push_back(std::log(std::abs(S)));
    }
    sp.phase_velocity = -w / fit_line(x, phase).slope;
    sp.attenuation = -fit_line(x, log_amp).slope;
    if (sp.attenuation > 0.0) sp.quality = std::numbers::pi * sp.frequency / (sp.attenuation * sp.phase_velocity);
    out.push_back(sp);
  }
  return out;
}

namespace {

// The planes and samples two records share, or InputError.
std::pair<Eigen::Index, Eigen::Index> shared(const PulseRecord& a, const PulseRecord& b, std::size_t planes) {
  const Eigen::Index n = planes == 0 ? a.signal.cols() : static_cast<Eigen::Index>(planes);
  const Eigen::Index samples = std::min(a.signal.rows(), b.signal.rows());
  if (n > a.signal.cols() || n > b.signal.cols() || samples == 0)
    throw InputError("pulse records: the two records do not share the planes compared");
  return {n, samples};
}

}  // namespace

double linearity_error(const PulseRecord& plus, const PulseRecord& minus, const PulseRecord* background,
                       std::size_t planes) {
  auto [n, samples] = shared(plus, minus, planes);
  if (background) samples = std::min(samples, shared(plus, *background, planes).second);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd p = plus.signal.col(k).head(samples), m = minus.signal.col(k).head(samples);
    if (background) {
      p -= background->signal.col(k).head(samples);
      m -= background->signal.col(k).head(samples);
    }
    const double peak = p.cwiseAbs().maxCoeff();
    if (peak > 0.0) worst = std::max(worst, (p + m).cwiseAbs().maxCoeff() / peak);
  }
  return worst;
}

double background_ratio(const PulseRecord& plus, const PulseRecord& background, std::size_t planes) {
  const auto [n, samples] = shared(plus, background, planes);
  double own = 0.0, signal = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    own = std::max(own, background.signal.col(k).head(samples).cwiseAbs().maxCoeff());
    signal = std::max(signal, (plus.signal.col(k).head(samples) - background.signal.col(k).head(samples)).cwiseAbs().maxCoeff());
  }
  return signal > 0.0 ? own / signal : 0.0;
}

PulseRecord subtract_background(PulseRecord record, const PulseRecord& background) {
  const auto [n, samples] = shared(record, background, 0);
  if (samples < record.signal.rows() || n < record.signal.cols())
    throw InputError("subtract_background: the background record is shorter than the pulse's");
  record.signal -= background.signal.topRows(record.signal.rows());
  return record;
}

}  // namespace granpack
